#pragma once
// A typed reader and its inbox (bus.h has the whole picture): the middleware's thread only moves
// samples into the inbox; take() hands the component the valid ones.

#include <limits>

#include "devre/runtime/links.h"
#include "devre/runtime/participant.h"

namespace devre {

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

  // A reader on site `site` of a lab: each sample crossing a faulted link is dropped or held
  // (links.h); `clock` is the participant's (its epoch places the faults' scenario times).
  void set_links(LinkFilter* links, std::string site, const Clock* clock) {
    links_ = links;
    site_ = std::move(site);
    links_clock_ = clock;
  }
  // A driving input of its component (participant.h, Drive): arrivals are noted and reported.
  void set_drive(Drive* drive) { drive_ = drive; }
  Drive* drive() const { return drive_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    bool any = false;
    bool queued = false;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      std::int64_t due_ns = kAtOnce;
      if constexpr (HasHeader<T>::value) {
        if (links_ != nullptr) {
          const auto& h = sample.header();
          const auto verdict = links_->judge(topic_, h.source_id(), site_, h.stamp_ns(), links_clock_->epoch_ns());
          if (verdict.drop) {
            // Lost on the link, yet arrived as far as the lockstep is concerned: nobody waits for it.
            auto& top = max_seq_[h.source_id()];
            top = std::max<std::uint64_t>(top, h.seq());
            counters_.link_dropped.fetch_add(1, std::memory_order_relaxed);
            any = true;
            continue;
          }
          if (verdict.due_ns != 0) {
            due_ns = verdict.due_ns;
            ++held_;
            counters_.link_delayed.fetch_add(1, std::memory_order_relaxed);
          }
        }
      }
      if (queue_.size() >= capacity_) {
        if (queue_.front().due_ns != kAtOnce) --held_;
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
      queue_.push_back({std::move(sample), due_ns, std::chrono::steady_clock::now()});
      ++received_;
      any = true;
      queued = true;
    }
    if (any) {
      arrived_.notify_all();
      // A driving sample of a data-triggered component steps it here (Drive::arrived), not its thread.
      const bool steps_here = queued && drive_ != nullptr && drive_->triggers();
      if (wakeup_ != nullptr && !steps_here) wakeup_->notify();
      if (steps_here) drive_->arrived();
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
  // order, so that samples from several writers come in the same order on every run. A sample a
  // delayed link holds waits until `now_ns` reaches its due time.
  // `newest` (if given) gets the arrival time of the newest sample handed over.
  std::vector<T> take_all(const Marks* marks, std::int64_t now_ns,
                          std::chrono::steady_clock::time_point* newest = nullptr) {
    std::vector<T> out;
    std::chrono::steady_clock::time_point last{};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::map<std::string, std::uint64_t, std::less<>>* topic_marks = nullptr;
      if (marks != nullptr && HasHeader<T>::value) {
        const auto it = marks->find(topic_);
        if (it != marks->end()) topic_marks = &it->second;
      }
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
          bool later = entry.due_ns > now_ns;
          if constexpr (HasHeader<T>::value) {
            if (!later && topic_marks != nullptr) {
              const auto m = topic_marks->find(entry.sample.header().source_id());
              later = m != topic_marks->end() && entry.sample.header().seq() > m->second;
            }
          }
          if (later) {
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
      std::stable_sort(out.begin(), out.end(), [](const T& a, const T& b) {
        const auto& ha = a.header();
        const auto& hb = b.header();
        if (ha.stamp_ns() != hb.stamp_ns()) return ha.stamp_ns() < hb.stamp_ns();
        if (ha.source_id() != hb.source_id()) return ha.source_id() < hb.source_id();
        return ha.seq() < hb.seq();
      });
    }
    if (newest != nullptr) *newest = last;
    return out;
  }

  bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing) override {
    if constexpr (!HasHeader<T>::value) {
      return true;
    } else {
      const auto topic_marks = marks.find(topic_);
      if (topic_marks == marks.end()) return true;
      std::unique_lock<std::mutex> lock(mutex_);
      for (const auto& mark : topic_marks->second) {
        const std::uint64_t seq = mark.second;  // named, not bound: the wait's lambda captures it
        if (seq == 0) continue;
        const std::string key(mark.first);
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
  static constexpr std::int64_t kAtOnce = std::numeric_limits<std::int64_t>::min();
  struct Entry {
    T sample;
    std::int64_t due_ns;  // kAtOnce, or held by a delayed link until then
    std::chrono::steady_clock::time_point arrived;
  };
  std::deque<Entry> queue_;
  std::size_t held_ = 0;  // entries a delayed link holds (the rest go at once)
  const Clock* tick_clock_ = nullptr;
  LinkFilter* links_ = nullptr;
  Drive* drive_ = nullptr;
  std::string site_;
  const Clock* links_clock_ = nullptr;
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
