#pragma once
// A typed reader and its inbox (bus.h has the whole picture): the middleware's thread only moves
// samples into the inbox; take() hands the component the valid ones.

#include <limits>
#include <optional>
#include <string_view>

#include "devre/runtime/participant.h"

namespace devre {

namespace detail {

template <typename T, typename = void>
struct HasHeader : std::false_type {};
template <typename T>
struct HasHeader<T, std::void_t<decltype(std::declval<const T&>().header())>> : std::true_type {};

// What an inbox needs of a sample's header (a typed sample's, a raw one's as parsed): views into
// the sample, valid while it lives.
struct SampleKey {
  std::int64_t stamp_ns;
  std::string_view source_id;
  std::uint64_t seq;
};
template <typename T>
SampleKey key_of(const T& sample) {
  const auto& h = sample.header();
  return {h.stamp_ns(), h.source_id(), h.seq()};
}

// What the middleware says of a sample taken (its SampleInfo).
struct SampleMeta {
  bool valid_data = false;
  std::int64_t source_timestamp_ns = 0;  // the writer's clock
};

// Everything of an inbox but its samples' type, compiled once (src/reader.cc): the middleware's
// listener, the state shared with the middleware's thread, the link faults, the lockstep's marks,
// the wake-ups.
class InboxCore : public InboxBase {
 public:
  InboxCore(std::string topic, std::size_t capacity, BusCounters& counters, Wakeup* wakeup, bool tracked);
  ~InboxCore() override;

  // The listener of this inbox's DDS reader: its samples to on_data_available(), its statuses
  // (deadline, liveliness, matches) to the counters below.
  eprosima::fastdds::dds::DataReaderListener* listener();

  // A reader on site `site` of a lab: each sample crossing a faulted link is dropped or held
  // (links.h); `clock` is the participant's (its epoch places the faults' scenario times).
  void set_links(LinkFilter* links, std::string site, const Clock* clock);
  // A driving input of its component (participant.h, Drive): arrivals are noted and reported.
  void set_drive(Drive* drive) { drive_ = drive; }
  Drive* drive() const { return drive_; }
  // Raw samples note the lockstep clock's time at arrival (thread-safe clocks only).
  void set_tick_clock(const Clock* clock) { tick_clock_ = clock; }

  bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing) override;

  const std::string& topic() const override { return topic_; }
  bool tracked() const override { return tracked_; }
  std::uint64_t received() const;
  std::size_t matched() const override { return matched_.load(std::memory_order_relaxed); }
  void reset_matched() override { matched_.store(0, std::memory_order_relaxed); }
  std::uint64_t deadline_missed() const { return deadline_missed_.load(std::memory_order_relaxed); }
  std::uint64_t liveliness_lost() const { return liveliness_lost_.load(std::memory_order_relaxed); }
  std::int32_t alive_writers() const { return alive_writers_.load(std::memory_order_relaxed); }

 protected:
  // In the middleware's thread: samples wait on `reader`.
  virtual void on_data_available(eprosima::fastdds::dds::DataReader* reader) = 0;
  // Takes the next sample of `reader` into `sample` (an object of the reader's type) and what the
  // middleware says of it into `meta`; false when none is left.
  static bool take_next(eprosima::fastdds::dds::DataReader* reader, void* sample, SampleMeta& meta);

  using TopicMarks = Marks::mapped_type;
  static constexpr std::int64_t kAtOnce = std::numeric_limits<std::int64_t>::min();  // not held
  static constexpr std::int64_t kDropped = kAtOnce + 1;                              // lost on a link

  // Under the lock, a sample that arrived: when it is due (kAtOnce, a delayed link's time), or
  // kDropped when its link lost it (counted, and its sequence noted: nobody waits for it).
  std::int64_t admit(const SampleKey& key);
  // Under the lock, a sample queued: its writer's newest sequence number.
  void note(const SampleKey& key);
  // Under the lock, the oldest sample dropped for a full inbox (`held`: a delayed link held it).
  void overflowed(bool held);
  // After a batch: wakes the waiters (or steps a data-triggered component here).
  void announce(bool any, bool queued);
  // The marks of this topic, or nullptr.
  const TopicMarks* marks_of(const Marks* marks) const;
  // Whether a sample due at `due_ns` waits past `now_ns` (a delayed link) or past the marks.
  static bool later(std::int64_t due_ns, std::int64_t now_ns, const TopicMarks* marks, const SampleKey* key);
  // The order of samples by (stamp, source, seq), ties in arrival order; nullopt if already so.
  static std::optional<std::vector<std::size_t>> order(const std::vector<SampleKey>& keys);

  const std::size_t capacity_;
  BusCounters& counters_;
  mutable std::mutex mutex_;
  std::size_t held_ = 0;  // queued samples a delayed link holds (the rest go at once)
  std::uint64_t received_ = 0;
  const Clock* tick_clock_ = nullptr;

 private:
  class Listener;
  std::unique_ptr<Listener> listener_;
  const std::string topic_;
  const bool tracked_;
  Wakeup* wakeup_;
  std::condition_variable arrived_;
  LinkFilter* links_ = nullptr;
  Drive* drive_ = nullptr;
  std::string site_;
  const Clock* links_clock_ = nullptr;
  std::map<std::string, std::uint64_t, std::less<>> max_seq_;  // per writer (source_id)
  std::atomic<std::size_t> matched_{0};
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<std::int32_t> alive_writers_{0};
};

// Receives samples in the middleware's thread and hands them over; nothing else. The part that
// depends on the samples' type: their queue.
template <typename T>
class Inbox final : public InboxCore {
 public:
  Inbox(std::string topic, std::size_t capacity, BusCounters& counters, Wakeup* wakeup)
      : InboxCore(std::move(topic), capacity, counters, wakeup, HasHeader<T>::value) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    SampleMeta meta;
    bool any = false;
    bool queued = false;
    while (take_next(reader, &sample, meta)) {
      if (!meta.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      std::int64_t due_ns = kAtOnce;
      if constexpr (HasHeader<T>::value) {
        due_ns = admit(key_of(sample));
        if (due_ns == kDropped) {
          any = true;
          continue;
        }
      }
      if (queue_.size() >= capacity_) {
        overflowed(queue_.front().due_ns != kAtOnce);
        queue_.pop_front();
      }
      if constexpr (std::is_same_v<T, RawSample>) {
        sample.source_timestamp_ns = meta.source_timestamp_ns;
        sample.received = std::chrono::steady_clock::now();
        sample.received_tick_ns = tick_clock_ != nullptr ? tick_clock_->now_ns() : -1;
      }
      if constexpr (HasHeader<T>::value) note(key_of(sample));
      queue_.push_back({std::move(sample), due_ns, std::chrono::steady_clock::now()});
      ++received_;
      any = true;
      queued = true;
    }
    announce(any, queued);
  }

  // Everything received, or with `marks` only what the marks cover (samples of writers the marks
  // do not name are handed over at once), oldest first; typed samples in (stamp, source, seq)
  // order, so that samples from several writers come in the same order on every run. A sample a
  // delayed link holds waits until `now_ns` reaches its due time.
  // `newest` (if given) gets the arrival time of the newest sample handed over.
  std::vector<T> take_all(const Marks* marks, std::int64_t now_ns,
                          std::chrono::steady_clock::time_point* newest = nullptr) {
    std::vector<T> out;
    std::chrono::steady_clock::time_point last{};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const TopicMarks* topic_marks = HasHeader<T>::value ? marks_of(marks) : nullptr;
      if (topic_marks == nullptr && held_ == 0) {
        out.reserve(queue_.size());
        for (auto& entry : queue_) {
          last = std::max(last, entry.arrived);
          out.push_back(std::move(entry.sample));
        }
        queue_.clear();
      } else {
        std::deque<Entry> keep;
        for (auto& entry : queue_) {
          bool wait = false;
          if constexpr (HasHeader<T>::value) {
            const SampleKey key = key_of(entry.sample);
            wait = later(entry.due_ns, now_ns, topic_marks, &key);
          } else {
            wait = later(entry.due_ns, now_ns, nullptr, nullptr);
          }
          if (wait) {
            keep.push_back(std::move(entry));
          } else {
            last = std::max(last, entry.arrived);
            out.push_back(std::move(entry.sample));
          }
        }
        queue_.swap(keep);
        held_ = static_cast<std::size_t>(
            std::count_if(queue_.begin(), queue_.end(), [](const Entry& e) { return e.due_ns != kAtOnce; }));
      }
    }
    if constexpr (HasHeader<T>::value) {
      std::vector<SampleKey> keys;
      keys.reserve(out.size());
      for (const T& s : out) keys.push_back(key_of(s));
      if (const auto by = order(keys)) {
        std::vector<T> sorted;
        sorted.reserve(out.size());
        for (const std::size_t i : *by) sorted.push_back(std::move(out[i]));
        out.swap(sorted);
      }
    }
    if (newest != nullptr) *newest = last;
    return out;
  }

 private:
  struct Entry {
    T sample;
    std::int64_t due_ns;  // kAtOnce, or held by a delayed link until then
    std::chrono::steady_clock::time_point arrived;
  };
  std::deque<Entry> queue_;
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
    std::chrono::steady_clock::time_point arrival{};
    std::vector<T> samples = inbox_->take_all(participant_->marks(), participant_->clock().now_ns(), &arrival);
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
        if (h.origin_ns() < 0) {
          participant_->reject(topic(), "header.origin_ns", "negative");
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
    if constexpr (detail::HasHeader<T>::value) {
      if (Drive* drive = inbox_->drive(); drive != nullptr && !samples.empty()) {
        // An origin of 0 is not known yet (its writer has taken no driving sample): it starts nothing.
        std::int64_t origin = 0;
        for (const auto& sample : samples) origin = std::max<std::int64_t>(origin, sample.header().origin_ns());
        drive->taken(origin, arrival);
      }
    }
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
    if (inbox_ != nullptr && !inbox_->released.load()) participant_->forget_reader(inbox_.get());
    inbox_.reset();
  }

 private:
  Participant* participant_ = nullptr;
  std::unique_ptr<detail::Inbox<T>> inbox_;
  std::optional<T> latest_;
};


}  // namespace devre
