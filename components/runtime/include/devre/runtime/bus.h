#pragma once
// The DDS side of a component: one Participant per component, typed writers and readers created
// from the QoS profiles named by the topic declarations (topics.h).
//
// Readers never run component code in the middleware's threads: the listener only moves samples
// into a bounded inbox, and the component takes them in its own loop. take() hands over only
// samples that pass validation (validate.h, and a stamp not ahead of the scenario clock); the
// others are counted per topic and reason and go nowhere.
//
// Lockstep (see lockstep.h): a participant in lockstep mode creates every endpoint reliable and
// keep-all (no sample lost, no deadline or liveliness in wall time), counts each writer's
// sequence number (its mark), and each take() hands over only the samples written before the
// tick being stepped (at most the tick's marks), in a fixed order (stamp, source, sequence): the
// same inputs at the same scenario time on every run, whatever the threads and processes do.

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

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "devre/runtime/component_config.h"
#include "devre/runtime/clock.h"
#include "devre/runtime/raw.h"
#include "devre/runtime/topics.h"
#include "devre/runtime/validate.h"

namespace devre {

// Thrown when a DDS entity cannot be created.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Network (which participant profile) and parse_network: component_config.h.

// Loads the embedded QoS profiles once per process (loading twice is an error in Fast DDS).
void load_qos_profiles();

// Counters shared by a component's readers and writers, reported in its health heartbeat.
struct BusCounters {
  std::atomic<std::uint64_t> samples_in{0};
  std::atomic<std::uint64_t> samples_out{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> inbox_overflow{0};
  std::atomic<std::uint64_t> rejected{0};
};

// Lockstep marks: per topic, per writer (header.source_id), the sequence number of the last
// sample written before the tick being stepped.
using Marks = std::map<std::string, std::map<std::string, std::uint64_t, std::less<>>, std::less<>>;

// A rejected input sample is reported here (the host counts it in the component's health).
using RejectSink = std::function<void(const std::string& topic, const std::string& field, const std::string& why)>;

// What a writer has written: its mark, read by the lockstep host between ticks.
struct WriterSeq {
  std::string topic;
  std::string source_id;
  std::atomic<std::uint64_t> seq{0};
  bool tracked = true;  // false: not part of lockstep (heartbeats)
  // The DDS writer; the participant may replace it before the first tick (Participant::relax).
  std::atomic<eprosima::fastdds::dds::DataWriter*> dds{nullptr};
};

namespace detail {
// What the participant needs of every inbox, whatever its type.
class InboxBase {
 public:
  virtual ~InboxBase() = default;
  // The DDS reader this inbox listens to; the participant may replace it before the first tick.
  std::atomic<eprosima::fastdds::dds::DataReader*> dds_reader{nullptr};
  virtual const std::string& topic() const = 0;
  virtual bool tracked() const = 0;  // keeps per-writer sequence numbers (typed samples)
  virtual std::size_t matched() const = 0;
  virtual void reset_matched() = 0;
  // Waits until every mark of this topic has arrived; false (and `missing` says what) at deadline.
  virtual bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline,
                          std::string* missing) = 0;
};
}  // namespace detail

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

  // `tracked` false: a writer outside lockstep (heartbeats), never waited for.
  template <typename T, typename P>
  Writer<T> writer(const Topic<T, P>& topic, WriterIdentity identity, bool tracked = true);
  // `capacity` bounds the inbox; the oldest sample is dropped (and counted) when full.
  template <typename T, typename P>
  Reader<T> reader(const Topic<T, P>& topic, std::size_t capacity = 64, Wakeup* wakeup = nullptr);
  // A writer of serialized samples (RawSample) of any declared topic; deleted with the
  // participant. Its samples must carry their own header (see introspect::encode).
  eprosima::fastdds::dds::DataWriter* raw_writer(const TopicInfo& topic);
  // A reader of serialized samples of any declared topic (see raw.h), unvalidated; in lockstep
  // it is tracked (marks, order) like a typed reader.
  // `best_effort`: match every writer whatever its reliability (monitoring tools).
  Reader<RawSample> raw_reader(const TopicInfo& topic, std::size_t capacity = 256, Wakeup* wakeup = nullptr,
                               bool best_effort = false);

  eprosima::fastdds::dds::DomainParticipant* dds() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const Clock& clock() const { return *clock_; }
  BusCounters& counters() { return counters_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }

  // True if this participant uses `type_name` as its generated type (not raw).
  bool typed(std::string_view type_name) const {
    auto it = type_raw_.find(type_name);
    return it != type_raw_.end() && !it->second;
  }
  // Finds or creates the DDS topic for `info`, registering `type` on first use. Throws BusError
  // when its type is already registered the other way (raw / typed) by this participant.
  eprosima::fastdds::dds::Topic* topic(const TopicInfo& info, eprosima::fastdds::dds::TypeSupport type);

  // --- validation ---
  // Where rejected samples are reported (the host's health book); without one they are counted
  // in counters().rejected only.
  void set_reject_sink(RejectSink sink) { reject_sink_ = std::move(sink); }
  void reject(const std::string& topic, const std::string& field, const std::string& why);
  // A sample stamped later than now + this is rejected (clock skew allowed between machines).
  std::int64_t stamp_tolerance_ns() const { return stamp_tolerance_ns_; }
  void set_stamp_tolerance_ns(std::int64_t ns) { stamp_tolerance_ns_ = ns; }

  // --- lockstep ---
  // Switches endpoint QoS to lockstep (keep all, no wall-clock deadline; reliable unless
  // `in_process`: every lockstep participant of the run is in this process); call before
  // creating any reader or writer.
  void enable_lockstep(bool in_process = false);
  bool lockstep() const { return lockstep_; }
  // The marks of the tick being stepped (set by the host between ticks; nullptr: no filter).
  void set_marks(const Marks* marks) { marks_.store(marks, std::memory_order_release); }
  const Marks* marks() const { return marks_.load(std::memory_order_acquire); }
  // Every tracked writer's mark, and per topic the count of tracked writers and readers.
  std::vector<system::WriterMark> writer_marks() const;
  std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>> endpoint_counts() const;
  // True once every tracked endpoint has matched as many peers as `totals` (topic -> writers,
  // readers over all sites) says exist; else `why` names one that has not.
  bool endpoints_matched(const std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>>& totals,
                         std::string* why) const;
  // Waits until every reader has received every sample the marks name; false at deadline.
  bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing);

  // Lockstep over several processes: recreates the `which` endpoints of `topics` best effort,
  // which within a process is lossless and far cheaper than the reliable protocol: the readers of
  // volatile topics whose every lockstep writer is in this process, the writers of those whose
  // every reader is here too (ComponentHost::relax_local_topics). Only before the first tick.
  // A host relaxes the readers of every participant first, then the writers: a best-effort
  // reader matches the reliable writer still there as well as the best-effort one to come, so
  // every endpoint stays compatible with its peers throughout (writers first would leave a
  // best-effort writer facing reliable readers, unmatched, until they change too).
  enum class Endpoints { kReaders, kWriters };
  void relax(const std::set<std::string, std::less<>>& topics, Endpoints which);

  std::shared_ptr<WriterSeq> track_writer(const TopicInfo& topic, const std::string& source_id, bool tracked,
                                          eprosima::fastdds::dds::DataWriter* writer);
  void track_reader(detail::InboxBase* inbox, eprosima::fastdds::dds::DataReaderListener* listener,
                    eprosima::fastdds::dds::DataReader* reader, const TopicInfo& info);
  // Deletes the DDS entity of a writer or reader and forgets it.
  void forget_writer(const std::shared_ptr<WriterSeq>& writer);
  void forget_reader(detail::InboxBase* inbox);
  eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicInfo& topic);
  eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicInfo& topic, bool best_effort = false);

 private:
  int domain_id_;
  std::string name_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  std::map<std::string, bool, std::less<>> type_raw_;  // type name -> registered raw
  BusCounters counters_;
  RejectSink reject_sink_;
  std::int64_t stamp_tolerance_ns_ = 500'000'000;
  bool lockstep_ = false;
  bool lockstep_in_process_ = false;
  std::atomic<const Marks*> marks_{nullptr};
  mutable std::mutex registry_mutex_;
  std::vector<std::shared_ptr<WriterSeq>> writers_;
  struct TrackedReader {
    eprosima::fastdds::dds::DataReaderListener* listener;
    TopicInfo info;
  };
  std::vector<detail::InboxBase*> inboxes_;
  std::map<detail::InboxBase*, TrackedReader> reader_info_;
  std::map<std::string, TopicInfo, std::less<>> writer_info_;
};

// A typed writer that fills the common header (stamp, sequence, source, id) of each sample.
template <typename T>
class Writer {
 public:
  Writer() = default;
  Writer(Participant& participant, WriterIdentity identity, std::shared_ptr<WriterSeq> seq)
      : participant_(&participant), identity_(std::move(identity)), seq_(std::move(seq)) {}
  ~Writer() { reset(); }
  Writer(Writer&& other) noexcept { *this = std::move(other); }
  Writer& operator=(Writer&& other) noexcept {
    if (this != &other) {
      reset();
      participant_ = other.participant_;
      identity_ = std::move(other.identity_);
      seq_ = std::move(other.seq_);
    }
    return *this;
  }

  explicit operator bool() const { return seq_ != nullptr; }

  // Stamps the header with the clock's time now and writes. Returns false if DDS refused it.
  bool write(T& sample) { return write_stamped(sample, participant_->clock().now_ns()); }
  // Same with an explicit stamp (a measurement taken earlier, a simulation step time).
  bool write_stamped(T& sample, std::int64_t stamp_ns) {
    common::Header& h = sample.header();
    const std::uint64_t seq = seq_->seq.load(std::memory_order_relaxed) + 1;
    h.stamp_ns(stamp_ns);
    h.seq(seq);
    h.source(identity_.source);
    h.source_id(identity_.source_id);
    const bool ok = seq_->dds.load(std::memory_order_acquire)->write(&sample);
    if (ok) {
      seq_->seq.store(seq, std::memory_order_release);  // the mark moves only past a written sample
      participant_->counters().samples_out.fetch_add(1, std::memory_order_relaxed);
    }
    return ok;
  }
  void set_source(common::Source source) { identity_.source = source; }
  common::Source source() const { return identity_.source; }
  std::uint64_t written() const { return seq_ ? seq_->seq.load() : 0; }
  // Waits until every matched reliable reader has acknowledged what was written.
  bool wait_acknowledged(std::chrono::milliseconds timeout);
  eprosima::fastdds::dds::DataWriter* dds() { return seq_ ? seq_->dds.load() : nullptr; }
  // Number of matched readers (discovery is asynchronous).
  std::size_t matched() const;

  void reset() {
    if (seq_ != nullptr) participant_->forget_writer(seq_);
    seq_.reset();
  }

 private:
  Participant* participant_ = nullptr;
  WriterIdentity identity_;
  std::shared_ptr<WriterSeq> seq_;
};

namespace detail {

template <typename T, typename = void>
struct HasHeader : std::false_type {};
template <typename T>
struct HasHeader<T, std::void_t<decltype(std::declval<const T&>().header())>> : std::true_type {};

// Receives samples in the middleware's thread and hands them over; nothing else.
template <typename T>
class Inbox final : public eprosima::fastdds::dds::DataReaderListener, public InboxBase {
 public:
  Inbox(std::string topic, std::size_t capacity, BusCounters& counters, Wakeup* wakeup)
      : topic_(std::move(topic)), capacity_(capacity), counters_(counters), wakeup_(wakeup) {}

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
      if constexpr (std::is_same_v<T, RawSample>) {
        sample.source_timestamp_ns = info.source_timestamp.to_ns();
        sample.received = std::chrono::steady_clock::now();
        sample.received_tick_ns = tick_clock_ != nullptr ? tick_clock_->now_ns() : -1;
      }
      if constexpr (HasHeader<T>::value) {
        auto& top = max_seq_[sample.header().source_id()];
        top = std::max<std::uint64_t>(top, sample.header().seq());
      }
      queue_.push_back(std::move(sample));
      ++received_;
      any = true;
    }
    if (any) {
      arrived_.notify_all();
      if (wakeup_ != nullptr) wakeup_->notify();
    }
  }

  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    counters_.deadline_missed.fetch_add(1, std::memory_order_relaxed);
    deadline_missed_.fetch_add(1, std::memory_order_relaxed);
    if (wakeup_ != nullptr) wakeup_->notify();
  }

  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    alive_writers_.store(status.alive_count, std::memory_order_relaxed);
    if (status.not_alive_count_change > 0) liveliness_lost_.fetch_add(1, std::memory_order_relaxed);
    if (wakeup_ != nullptr) wakeup_->notify();
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.store(static_cast<std::size_t>(status.current_count), std::memory_order_relaxed);
  }

  // Everything received, or with `marks` only what the marks cover (samples of writers the marks
  // do not name are handed over at once), oldest first; typed samples in (stamp, source, seq)
  // order, so that samples from several writers come in the same order on every run.
  std::vector<T> take_all(const Marks* marks) {
    std::vector<T> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (marks == nullptr || !HasHeader<T>::value) {
        out.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
        queue_.clear();
      } else if constexpr (HasHeader<T>::value) {
        const auto topic_marks = marks->find(topic_);
        std::deque<T> keep;
        for (auto& sample : queue_) {
          bool later = false;
          if (topic_marks != marks->end()) {
            const auto m = topic_marks->second.find(sample.header().source_id());
            later = m != topic_marks->second.end() && sample.header().seq() > m->second;
          }
          if (later) keep.push_back(std::move(sample));
          else out.push_back(std::move(sample));
        }
        queue_.swap(keep);
      }
    }
    if constexpr (HasHeader<T>::value) {
      std::stable_sort(out.begin(), out.end(), [](const T& a, const T& b) {
        const auto& ha = a.header();
        const auto& hb = b.header();
        if (ha.stamp_ns() != hb.stamp_ns()) return ha.stamp_ns() < hb.stamp_ns();
        if (ha.source_id() != hb.source_id()) return ha.source_id() < hb.source_id();
        return ha.seq() < hb.seq();
      });
    }
    return out;
  }

  bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing) override {
    if constexpr (!HasHeader<T>::value) {
      return true;
    } else {
      const auto topic_marks = marks.find(topic_);
      if (topic_marks == marks.end()) return true;
      std::unique_lock<std::mutex> lock(mutex_);
      for (const auto& [source, seq] : topic_marks->second) {
        if (seq == 0) continue;
        const std::string key(source);
        const bool ok = arrived_.wait_until(lock, deadline, [&] {
          const auto it = max_seq_.find(key);
          return it != max_seq_.end() && it->second >= seq;
        });
        if (!ok) {
          const auto it = max_seq_.find(key);
          if (missing != nullptr) {
            *missing = topic_ + ": sample " + std::to_string(seq) + " of " + key + " never arrived (last " +
                       std::to_string(it == max_seq_.end() ? 0 : it->second) + ")";
          }
          return false;
        }
      }
      return true;
    }
  }

  const std::string& topic() const override { return topic_; }
  bool tracked() const override { return HasHeader<T>::value; }
  // Raw samples note the lockstep clock's time at arrival (thread-safe clocks only).
  void set_tick_clock(const Clock* clock) { tick_clock_ = clock; }
  std::uint64_t received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  std::size_t matched() const override { return matched_.load(std::memory_order_relaxed); }
  void reset_matched() override { matched_.store(0, std::memory_order_relaxed); }
  std::uint64_t deadline_missed() const { return deadline_missed_.load(std::memory_order_relaxed); }
  std::uint64_t liveliness_lost() const { return liveliness_lost_.load(std::memory_order_relaxed); }
  std::int32_t alive_writers() const { return alive_writers_.load(std::memory_order_relaxed); }

 private:
  const std::string topic_;
  const std::size_t capacity_;
  BusCounters& counters_;
  Wakeup* wakeup_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<T> queue_;
  const Clock* tick_clock_ = nullptr;
  std::map<std::string, std::uint64_t, std::less<>> max_seq_;  // per writer (source_id)
  std::uint64_t received_ = 0;
  std::atomic<std::size_t> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<std::int32_t> alive_writers_{0};
};

}  // namespace detail

// A typed reader. The component's loop calls take() for every valid sample received since the
// last call; latest() keeps the newest valid sample ever taken, for latest-value inputs.
template <typename T>
class Reader {
 public:
  Reader() = default;
  Reader(Participant& participant, std::unique_ptr<detail::Inbox<T>> inbox)
      : participant_(&participant), inbox_(std::move(inbox)) {}
  ~Reader() { reset(); }
  Reader(Reader&& other) noexcept { *this = std::move(other); }
  Reader& operator=(Reader&& other) noexcept {
    if (this != &other) {
      reset();
      participant_ = other.participant_;
      inbox_ = std::move(other.inbox_);
      latest_ = std::move(other.latest_);
    }
    return *this;
  }

  explicit operator bool() const { return inbox_ != nullptr; }

  // Valid samples received since the last take(), oldest first (in lockstep: those written
  // before the tick being stepped). Invalid ones are reported to the participant's reject sink.
  std::vector<T> take() {
    std::vector<T> samples = inbox_->take_all(participant_->marks());
    if (samples.empty()) return samples;
    participant_->counters().samples_in.fetch_add(samples.size(), std::memory_order_relaxed);
    // Raw samples are handed over as they came (the recorder keeps even what others reject).
    if constexpr (detail::HasHeader<T>::value && !std::is_same_v<T, RawSample>) {
      const std::int64_t limit = participant_->clock().now_ns() + participant_->stamp_tolerance_ns();
      auto bad = [&](const T& sample) {
        const common::Header& h = sample.header();
        if (static_cast<int>(h.source()) < 0 || static_cast<int>(h.source()) > static_cast<int>(common::SOURCE_REPLAY)) {
          participant_->reject(topic(), "header.source", "unknown value " + std::to_string(static_cast<int>(h.source())));
          return true;
        }
        if (h.stamp_ns() > limit) {
          participant_->reject(topic(), "header.stamp_ns",
                               "ahead of the scenario clock by more than " +
                                   std::to_string(ns_to_s(participant_->stamp_tolerance_ns())) + " s");
          return true;
        }
        if (auto why = invalid(sample)) {
          participant_->reject(topic(), why->field, why->why);
          return true;
        }
        return false;
      };
      samples.erase(std::remove_if(samples.begin(), samples.end(), bad), samples.end());
    }
    if (!samples.empty()) latest_ = samples.back();
    return samples;
  }
  const std::string& topic() const { return inbox_->topic(); }
  // The newest sample taken so far (call take() first in each loop iteration).
  const std::optional<T>& latest() const { return latest_; }
  std::uint64_t received() const { return inbox_->received(); }
  std::size_t matched() const { return inbox_->matched(); }
  std::uint64_t deadline_missed() const { return inbox_->deadline_missed(); }
  // Times a matched writer lost its liveliness (safety profile: it stopped asserting it).
  std::uint64_t liveliness_lost() const { return inbox_->liveliness_lost(); }
  std::int32_t alive_writers() const { return inbox_->alive_writers(); }

  void reset() {
    if (inbox_ != nullptr) participant_->forget_reader(inbox_.get());
    inbox_.reset();
  }

 private:
  Participant* participant_ = nullptr;
  std::unique_ptr<detail::Inbox<T>> inbox_;
  std::optional<T> latest_;
};

template <typename T>
std::size_t Writer<T>::matched() const {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  seq_->dds.load()->get_publication_matched_status(status);
  return static_cast<std::size_t>(status.current_count);
}

template <typename T>
bool Writer<T>::wait_acknowledged(std::chrono::milliseconds timeout) {
  if (seq_ == nullptr) return true;
  eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(timeout.count() / 1000),
                                   static_cast<std::uint32_t>((timeout.count() % 1000) * 1000000));
  return seq_->dds.load()->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}

template <typename T, typename P>
Writer<T> Participant::writer(const Topic<T, P>& topic_decl, WriterIdentity identity, bool tracked) {
  auto* t = topic(topic_decl.info, eprosima::fastdds::dds::TypeSupport(new P()));
  auto* w = publisher_->create_datawriter(t, writer_qos(topic_decl.info));
  if (w == nullptr) {
    throw BusError("cannot create writer for " + std::string(topic_decl.info.name) + " with profile " +
                   std::string(topic_decl.info.profile));
  }
  auto seq = track_writer(topic_decl.info, identity.source_id, tracked, w);
  return Writer<T>(*this, std::move(identity), std::move(seq));
}

template <typename T, typename P>
Reader<T> Participant::reader(const Topic<T, P>& topic_decl, std::size_t capacity, Wakeup* wakeup) {
  auto* t = topic(topic_decl.info, eprosima::fastdds::dds::TypeSupport(new P()));
  // In lockstep nothing may be dropped while a tick's samples wait to be taken.
  if (lockstep_) capacity = std::max<std::size_t>(capacity, 1 << 16);
  auto inbox = std::make_unique<detail::Inbox<T>>(std::string(topic_decl.info.name), capacity, counters_, wakeup);
  auto* r = subscriber_->create_datareader(t, reader_qos(topic_decl.info), inbox.get(),
                                           eprosima::fastdds::dds::StatusMask::all());
  if (r == nullptr) {
    throw BusError("cannot create reader for " + std::string(topic_decl.info.name) + " with profile " +
                   std::string(topic_decl.info.profile));
  }
  track_reader(inbox.get(), inbox.get(), r, topic_decl.info);
  return Reader<T>(*this, std::move(inbox));
}

// Reads a topic that this participant uses typed and hands its samples over serialized again
// (plain CDR, as on the wire), for the tools that take every topic as bytes (the recorder, the
// web bridge) on a participant that already has the type typed (its host's heartbeats, its own
// commands): one participant registers a type one way only.
template <typename T, typename P>
std::function<std::vector<RawSample>()> typed_as_raw(Participant& bus, const Topic<T, P>& topic,
                                                     std::size_t capacity = 4096, Wakeup* wakeup = nullptr) {
  auto reader = std::make_shared<Reader<T>>(bus.reader(topic, capacity, wakeup));
  // Made once: a generated type support computes the type's bound in its constructor, which for
  // system::Health (a sequence of device links) cost more than the serialisation of a poll.
  auto type = std::make_shared<P>();
  return [reader, type] {
    std::vector<RawSample> out;
    for (auto& s : reader->take()) {
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(&s)());
      if (!type->serialize(&s, &payload)) continue;
      RawSample raw;
      raw.bytes.assign(payload.data, payload.data + payload.length);
      raw.header_.parse(raw.bytes);
      raw.received = std::chrono::steady_clock::now();
      out.push_back(std::move(raw));
    }
    return out;
  };
}

}  // namespace devre
