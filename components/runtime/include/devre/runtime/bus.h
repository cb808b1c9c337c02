#pragma once
// The DDS side of a component: one Participant per component, typed writers and readers created
// from the QoS profiles named by the topic declarations (topics.h).
//
// Readers never run component code in the middleware's threads: the listener only moves samples
// into a bounded inbox, and the component takes them in its own loop.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "devre/runtime/clock.h"
#include "devre/runtime/raw.h"
#include "devre/runtime/topics.h"

namespace devre {

// Thrown when a DDS entity cannot be created.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which participant profile to use (idl/qos/profiles.xml).
enum class Network {
  kLocal,  // this machine only: loopback UDP + shared memory
  kLab,    // several machines: default transports, multicast or a discovery server
};

// Parses "local" / "lab"; throws std::invalid_argument otherwise.
Network parse_network(const std::string& name);

// Loads the embedded QoS profiles once per process (loading twice is an error in Fast DDS).
void load_qos_profiles();

// Counters shared by a component's readers and writers, reported in its health heartbeat.
struct BusCounters {
  std::atomic<std::uint64_t> samples_in{0};
  std::atomic<std::uint64_t> samples_out{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> inbox_overflow{0};
};

// Wakes a component's loop when a sample arrives on a reader that asks for it.
class Wakeup {
 public:
  void notify();
  // Waits until notified or until `deadline`; returns true if notified.
  bool wait_until(std::chrono::steady_clock::time_point deadline);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

template <typename T>
class Writer;
template <typename T>
class Reader;

// What a writer puts in the header of each sample it writes.
struct WriterIdentity {
  common::Source source = common::SOURCE_VIRTUAL;
  std::string source_id;
};

class Participant {
 public:
  // Creates a DDS participant named `name` on `domain_id`. Throws BusError.
  // `listener`, if given, receives discovery callbacks (tools such as `devre topics`).
  Participant(int domain_id, const std::string& name, Network network = Network::kLocal,
              const Clock* clock = nullptr,
              eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <typename T, typename P>
  Writer<T> writer(const Topic<T, P>& topic, WriterIdentity identity);
  // `capacity` bounds the inbox; the oldest sample is dropped (and counted) when full.
  template <typename T, typename P>
  Reader<T> reader(const Topic<T, P>& topic, std::size_t capacity = 64, Wakeup* wakeup = nullptr);
  // A writer of serialized samples (RawSample) of any declared topic; deleted with the
  // participant. Its samples must carry their own header (see introspect::encode).
  eprosima::fastdds::dds::DataWriter* raw_writer(const TopicInfo& topic);
  // A reader of serialized samples of any declared topic (see raw.h).
  Reader<RawSample> raw_reader(const TopicInfo& topic, std::size_t capacity = 256, Wakeup* wakeup = nullptr);

  eprosima::fastdds::dds::DomainParticipant* dds() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const Clock& clock() const { return *clock_; }
  BusCounters& counters() { return counters_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }

  // Finds or creates the DDS topic for `info`, registering `type` on first use.
  eprosima::fastdds::dds::Topic* topic(const TopicInfo& info, eprosima::fastdds::dds::TypeSupport type);

 private:
  int domain_id_;
  std::string name_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  BusCounters counters_;
};

// A typed writer that fills the common header (stamp, sequence, source, id) of each sample.
template <typename T>
class Writer {
 public:
  Writer() = default;
  Writer(Participant& participant, eprosima::fastdds::dds::DataWriter* writer, WriterIdentity identity)
      : participant_(&participant), writer_(writer), identity_(std::move(identity)) {}
  ~Writer() { reset(); }
  Writer(Writer&& other) noexcept { *this = std::move(other); }
  Writer& operator=(Writer&& other) noexcept {
    if (this != &other) {
      reset();
      participant_ = other.participant_;
      writer_ = other.writer_;
      identity_ = std::move(other.identity_);
      seq_ = other.seq_;
      other.writer_ = nullptr;
    }
    return *this;
  }

  explicit operator bool() const { return writer_ != nullptr; }

  // Stamps the header with the clock's time now and writes. Returns false if DDS refused it.
  bool write(T& sample) { return write_stamped(sample, participant_->clock().now_ns()); }
  // Same with an explicit stamp (a measurement taken earlier, a simulation step time).
  bool write_stamped(T& sample, std::int64_t stamp_ns) {
    common::Header& h = sample.header();
    h.stamp_ns(stamp_ns);
    h.seq(++seq_);
    h.source(identity_.source);
    h.source_id(identity_.source_id);
    const bool ok = writer_->write(&sample);
    if (ok) participant_->counters().samples_out.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  void set_source(common::Source source) { identity_.source = source; }
  std::uint64_t written() const { return seq_; }
  eprosima::fastdds::dds::DataWriter* dds() { return writer_; }
  // Number of matched readers (discovery is asynchronous).
  std::size_t matched() const;

  void reset() {
    if (writer_ != nullptr) participant_->publisher()->delete_datawriter(writer_);
    writer_ = nullptr;
  }

 private:
  Participant* participant_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  WriterIdentity identity_;
  std::uint64_t seq_ = 0;
};

namespace detail {

// Receives samples in the middleware's thread and hands them over; nothing else.
template <typename T>
class Inbox final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  Inbox(std::size_t capacity, BusCounters& counters, Wakeup* wakeup)
      : capacity_(capacity), counters_(counters), wakeup_(wakeup) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    bool any = false;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        counters_.inbox_overflow.fetch_add(1, std::memory_order_relaxed);
      }
      queue_.push_back(sample);
      ++received_;
      any = true;
    }
    if (any && wakeup_ != nullptr) wakeup_->notify();
  }

  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    counters_.deadline_missed.fetch_add(1, std::memory_order_relaxed);
    deadline_missed_.fetch_add(1, std::memory_order_relaxed);
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.store(static_cast<std::size_t>(status.current_count), std::memory_order_relaxed);
  }

  std::vector<T> take_all() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<T> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
    queue_.clear();
    return out;
  }

  std::uint64_t received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::size_t matched() const { return matched_.load(std::memory_order_relaxed); }
  std::uint64_t deadline_missed() const { return deadline_missed_.load(std::memory_order_relaxed); }

 private:
  const std::size_t capacity_;
  BusCounters& counters_;
  Wakeup* wakeup_;
  mutable std::mutex mutex_;
  std::deque<T> queue_;
  std::uint64_t received_ = 0;
  std::atomic<std::size_t> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
};

}  // namespace detail

// A typed reader. The component's loop calls take() for everything received since the last
// call; latest() keeps the newest sample ever taken, for latest-value inputs.
template <typename T>
class Reader {
 public:
  Reader() = default;
  Reader(Participant& participant, eprosima::fastdds::dds::DataReader* reader,
         std::unique_ptr<detail::Inbox<T>> inbox)
      : participant_(&participant), reader_(reader), inbox_(std::move(inbox)) {}
  ~Reader() { reset(); }
  Reader(Reader&& other) noexcept { *this = std::move(other); }
  Reader& operator=(Reader&& other) noexcept {
    if (this != &other) {
      reset();
      participant_ = other.participant_;
      reader_ = other.reader_;
      inbox_ = std::move(other.inbox_);
      latest_ = std::move(other.latest_);
      other.reader_ = nullptr;
    }
    return *this;
  }

  explicit operator bool() const { return reader_ != nullptr; }

  // Samples received since the last take(), oldest first.
  std::vector<T> take() {
    std::vector<T> samples = inbox_->take_all();
    if (!samples.empty()) {
      participant_->counters().samples_in.fetch_add(samples.size(), std::memory_order_relaxed);
      latest_ = samples.back();
    }
    return samples;
  }
  // The newest sample taken so far (call take() first in each loop iteration).
  const std::optional<T>& latest() const { return latest_; }
  std::uint64_t received() const { return inbox_->received(); }
  std::size_t matched() const { return inbox_->matched(); }
  std::uint64_t deadline_missed() const { return inbox_->deadline_missed(); }

  void reset() {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      participant_->subscriber()->delete_datareader(reader_);
    }
    reader_ = nullptr;
    inbox_.reset();
  }

 private:
  Participant* participant_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::unique_ptr<detail::Inbox<T>> inbox_;
  std::optional<T> latest_;
};

template <typename T>
std::size_t Writer<T>::matched() const {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return static_cast<std::size_t>(status.current_count);
}

template <typename T, typename P>
Writer<T> Participant::writer(const Topic<T, P>& topic_decl, WriterIdentity identity) {
  auto* t = topic(topic_decl.info, eprosima::fastdds::dds::TypeSupport(new P()));
  auto* w = publisher_->create_datawriter_with_profile(t, std::string(topic_decl.info.profile));
  if (w == nullptr) {
    throw BusError("cannot create writer for " + std::string(topic_decl.info.name) + " with profile " +
                   std::string(topic_decl.info.profile));
  }
  return Writer<T>(*this, w, std::move(identity));
}

template <typename T, typename P>
Reader<T> Participant::reader(const Topic<T, P>& topic_decl, std::size_t capacity, Wakeup* wakeup) {
  auto* t = topic(topic_decl.info, eprosima::fastdds::dds::TypeSupport(new P()));
  auto inbox = std::make_unique<detail::Inbox<T>>(capacity, counters_, wakeup);
  auto* r = subscriber_->create_datareader_with_profile(
      t, std::string(topic_decl.info.profile), inbox.get(), eprosima::fastdds::dds::StatusMask::all());
  if (r == nullptr) {
    throw BusError("cannot create reader for " + std::string(topic_decl.info.name) + " with profile " +
                   std::string(topic_decl.info.profile));
  }
  return Reader<T>(*this, r, std::move(inbox));
}

}  // namespace devre
