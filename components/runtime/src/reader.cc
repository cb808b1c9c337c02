// What every reader is whatever its samples' type (reader.h): the inbox's core and the creation
// of its DDS reader.

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <numeric>

#include "devre/runtime/bus.h"
#include "devre/runtime/links.h"
#include "devre/runtime/raw_type.h"
#include "devre/runtime/security.h"

namespace devre {

Reader<RawSample> Participant::raw_reader(const TopicInfo& declared, std::size_t capacity, Wakeup* wakeup,
                                          bool best_effort) {
  const TopicInfo info = scoped(declared);
  auto inbox = std::make_unique<detail::Inbox<RawSample>>(std::string(info.name), capacity, counters_, wakeup);
  if (lockstep_) inbox->set_tick_clock(clock_);
  open_reader(info, new RawPubSubType(std::string(info.type_name)), *inbox, /*raw=*/true, best_effort);
  return Reader<RawSample>(*this, std::move(inbox));
}

void Participant::open_reader(const TopicInfo& info, eprosima::fastdds::dds::TopicDataType* type,
                              detail::InboxCore& inbox, bool raw, bool best_effort) {
  auto* t = topic(info, eprosima::fastdds::dds::TypeSupport(type));
  if (links_) inbox.set_links(links_.get(), site_, clock_);
  if (!raw && drive_.drives(info.name)) inbox.set_drive(&drive_);
  const std::uint64_t refused = security::refusals().count;
  auto* r = subscriber_->create_datareader(t, reader_qos(info, best_effort), inbox.listener(),
                                          eprosima::fastdds::dds::StatusMask::all());
  if (r == nullptr) {
    throw BusError(creation_failed(raw ? "cannot create raw reader for " + std::string(info.name)
                                       : "cannot create reader for " + std::string(info.name) + " with profile " +
                                             std::string(info.profile),
                                   refused));
  }
  track_reader(&inbox, inbox.listener(), r, info);
}

namespace detail {

// The middleware's side of an inbox: what arrives on its reader, and the reader's statuses.
class InboxCore::Listener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit Listener(InboxCore& inbox) : inbox_(inbox) {}

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { inbox_.on_data_available(reader); }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    inbox_.counters_.deadline_missed.fetch_add(1, std::memory_order_relaxed);
    inbox_.deadline_missed_.fetch_add(1, std::memory_order_relaxed);
    if (inbox_.wakeup_ != nullptr) inbox_.wakeup_->notify();
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override {
    inbox_.alive_writers_.store(status.alive_count, std::memory_order_relaxed);
    if (status.not_alive_count_change > 0) inbox_.liveliness_lost_.fetch_add(1, std::memory_order_relaxed);
    if (inbox_.wakeup_ != nullptr) inbox_.wakeup_->notify();
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    inbox_.matched_.store(static_cast<std::size_t>(status.current_count), std::memory_order_relaxed);
  }

 private:
  InboxCore& inbox_;
};

InboxCore::InboxCore(std::string topic, std::size_t capacity, BusCounters& counters, Wakeup* wakeup, bool tracked)
    : capacity_(capacity),
      counters_(counters),
      listener_(std::make_unique<Listener>(*this)),
      topic_(std::move(topic)),
      tracked_(tracked),
      wakeup_(wakeup) {}

InboxCore::~InboxCore() = default;

eprosima::fastdds::dds::DataReaderListener* InboxCore::listener() { return listener_.get(); }

bool InboxCore::take_next(eprosima::fastdds::dds::DataReader* reader, void* sample, SampleMeta& meta) {
  eprosima::fastdds::dds::SampleInfo info;
  if (reader->take_next_sample(sample, &info) != ReturnCode_t::RETCODE_OK) return false;
  meta.valid_data = info.valid_data;
  meta.source_timestamp_ns = info.source_timestamp.to_ns();
  return true;
}

void InboxCore::set_links(LinkFilter* links, std::string site, const Clock* clock) {
  links_ = links;
  site_ = std::move(site);
  links_clock_ = clock;
}

std::int64_t InboxCore::admit(const SampleKey& key) {
  if (links_ == nullptr) return kAtOnce;
  const auto verdict = links_->judge(topic_, key.source_id, site_, key.stamp_ns, links_clock_->epoch_ns());
  if (verdict.drop) {
    // Lost on the link, yet arrived as far as the lockstep is concerned: nobody waits for it.
    note(key);
    counters_.link_dropped.fetch_add(1, std::memory_order_relaxed);
    return kDropped;
  }
  if (verdict.due_ns == 0) return kAtOnce;
  ++held_;
  counters_.link_delayed.fetch_add(1, std::memory_order_relaxed);
  return verdict.due_ns;
}

void InboxCore::note(const SampleKey& key) {
  auto it = max_seq_.find(key.source_id);
  if (it == max_seq_.end()) it = max_seq_.emplace(std::string(key.source_id), 0).first;
  it->second = std::max<std::uint64_t>(it->second, key.seq);
}

void InboxCore::overflowed(bool held) {
  if (held) --held_;
  counters_.inbox_overflow.fetch_add(1, std::memory_order_relaxed);
}

void InboxCore::announce(bool any, bool queued) {
  if (!any) return;
  arrived_.notify_all();
  // A driving sample of a data-triggered component steps it here (Drive::arrived), not its thread.
  const bool steps_here = queued && drive_ != nullptr && drive_->triggers();
  if (wakeup_ != nullptr && !steps_here) wakeup_->notify();
  if (steps_here) drive_->arrived();
}

const InboxCore::TopicMarks* InboxCore::marks_of(const Marks* marks) const {
  if (marks == nullptr) return nullptr;
  const auto it = marks->find(topic_);
  return it != marks->end() ? &it->second : nullptr;
}

bool InboxCore::later(std::int64_t due_ns, std::int64_t now_ns, const TopicMarks* marks, const SampleKey* key) {
  if (due_ns > now_ns) return true;
  if (marks == nullptr || key == nullptr) return false;
  const auto m = marks->find(key->source_id);
  return m != marks->end() && key->seq > m->second;
}

std::optional<std::vector<std::size_t>> InboxCore::order(const std::vector<SampleKey>& keys) {
  const auto before = [&](std::size_t a, std::size_t b) {
    const SampleKey& ka = keys[a];
    const SampleKey& kb = keys[b];
    if (ka.stamp_ns != kb.stamp_ns) return ka.stamp_ns < kb.stamp_ns;
    if (ka.source_id != kb.source_id) return ka.source_id < kb.source_id;
    return ka.seq < kb.seq;
  };
  std::vector<std::size_t> by(keys.size());
  std::iota(by.begin(), by.end(), std::size_t{0});
  if (std::is_sorted(by.begin(), by.end(), before)) return std::nullopt;
  std::stable_sort(by.begin(), by.end(), before);
  return by;
}

std::uint64_t InboxCore::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

bool InboxCore::wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing) {
  if (!tracked_) return true;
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

}  // namespace detail
}  // namespace devre
