#pragma once
// The participant of a component (bus.h has the whole picture): the counters, the lockstep marks,
// the wake-up a reader gives its component, and the Participant that owns the DDS entities.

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
#include "devre/runtime/security.h"
#include "devre/runtime/topics.h"
#include "devre/runtime/validate.h"

// The middleware's classes this header names: their headers are compiled where they are used
// (src/, and the tools that speak to Fast DDS themselves), not in every component.
namespace eprosima::fastdds::dds {
class DataReader;
class DataReaderListener;
class DataReaderQos;
class DataWriter;
class DataWriterQos;
class DomainParticipant;
class DomainParticipantListener;
class Publisher;
class Subscriber;
class Topic;
class TypeSupport;
}  // namespace eprosima::fastdds::dds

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
  std::atomic<std::uint64_t> link_dropped{0};  // lost on a faulted link of a lab (links.h)
  std::atomic<std::uint64_t> link_delayed{0};  // held by a delayed link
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
  std::atomic<bool> released{false};  // the participant deleted it (release_endpoints)
};

namespace detail {
// What the participant needs of every inbox, whatever its type.
class InboxBase {
 public:
  virtual ~InboxBase() = default;
  // The DDS reader this inbox listens to; the participant may replace it before the first tick.
  std::atomic<eprosima::fastdds::dds::DataReader*> dds_reader{nullptr};
  std::atomic<bool> released{false};  // the participant deleted its reader (release_endpoints)
  virtual const std::string& topic() const = 0;
  virtual bool tracked() const = 0;  // keeps per-writer sequence numbers (typed samples)
  virtual std::size_t matched() const = 0;
  virtual void reset_matched() = 0;
  // Waits until every mark of this topic has arrived; false (and `missing` says what) at deadline.
  virtual bool wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline,
                          std::string* missing) = 0;
};
class InboxCore;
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

// A component's driving inputs (Component::driving_inputs) as its participant sees them: the
// origin its outputs carry (header.origin_ns: the newest origin among the driving samples taken),
// its own reaction latency (from the arrival of a driving sample to the first output written after
// taking it, wall time: Health.latency_*), and what runs when a driving sample arrives (the host's
// data-triggered step in real time). A participant without driving inputs starts chains: what it
// writes is its own origin.
class Drive {
 public:
  using steady = std::chrono::steady_clock;
  // The driving topics; set before the readers are created.
  void set_topics(std::set<std::string, std::less<>> topics) { topics_ = std::move(topics); }
  bool drives(std::string_view topic) const { return topics_.find(topic) != topics_.end(); }
  bool active() const { return !topics_.empty(); }
  const std::set<std::string, std::less<>>& topics() const { return topics_; }
  // Runs in the middleware's thread when a driving sample has been queued; set before the readers.
  void set_trigger(std::function<void()> trigger) { trigger_ = std::move(trigger); }
  bool triggers() const { return static_cast<bool>(trigger_); }
  void arrived() { trigger_(); }
  // take() handed over driving samples: the newest origin among them and when the newest arrived.
  void taken(std::int64_t origin_ns, steady::time_point arrival);
  // A tracked write at `stamp_ns`: the origin to put in its header; notes the latency of the first
  // write after a take.
  std::int64_t on_write(std::int64_t stamp_ns);
  // The latencies noted since the last call [us] (at most the last 4096).
  std::vector<double> drain_latencies_us();

 private:
  std::set<std::string, std::less<>> topics_;
  std::function<void()> trigger_;
  std::mutex mutex_;
  std::int64_t origin_ns_ = 0;
  std::optional<steady::time_point> pending_;
  std::vector<double> latencies_us_;
};

template <typename T>
class Writer;
template <typename T>
class Reader;
class LinkFilter;

// What a writer puts in the header of each sample it writes.
struct WriterIdentity {
  common::Source source = common::SOURCE_VIRTUAL;
  std::string source_id;
};

// Participants kept for reuse. While enabled, a Participant made without a listener does not
// delete its DDS participant when it goes: it deletes the participant's endpoints, topics and
// types and keeps it, and the next Participant of the same name, domain, network and security
// takes it, already discovered by the others kept beside it. Successive lockstep runs in one
// process (`devre run --serve`, devre batch's workers) so skip creating, discovering and deleting
// 15 participants each (docs/ARCHITECTURE.md, "Successive runs in one process"). Off by default:
// a participant that goes is gone for its peers.
namespace participant_pool {
void enable();
// Participants kept now (not in use).
std::size_t kept();
// Deletes every kept participant.
void clear();
}  // namespace participant_pool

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
  template <typename T>
  Writer<T> writer(const Topic<T>& topic, WriterIdentity identity, bool tracked = true);
  // `capacity` bounds the inbox; the oldest sample is dropped (and counted) when full.
  template <typename T>
  Reader<T> reader(const Topic<T>& topic, std::size_t capacity = 64, Wakeup* wakeup = nullptr);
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

  // --- tracing and data-triggered steps ---
  Drive& drive() { return drive_; }

  // The topics this participant may write and read (its component's ports, component_config.h).
  // Once set, an endpoint outside them is refused with a BusError naming the topic and the kind;
  // unset (a tool, the host's own participants), nothing is checked here.
  // `what` failed; with the security refusal that caused it, if one was logged since `refused_before`
  // (security::refusals().count before the attempt).
  std::string creation_failed(const std::string& what, std::uint64_t refused_before) const;

  void set_ports(Ports ports, std::string owner) {
    ports_ = std::move(ports);
    ports_owner_ = std::move(owner);
  }

  // --- a fleet ---
  // This participant's component is in vehicle `vehicle` of the scenario's fleet: every topic it
  // writes or reads without naming a vehicle is that vehicle's own (topics::of_vehicle); call
  // before creating endpoints. Empty (the default): the topics as declared.
  void set_vehicle(std::string vehicle) { vehicle_ = std::move(vehicle); }
  const std::string& vehicle() const { return vehicle_; }
  // `info` as this participant uses it: its vehicle's.
  TopicInfo scoped(const TopicInfo& info) const { return topics::of_vehicle(info, vehicle_); }

  // --- a lab's links ---
  // This participant's component is hosted on `site` of the run's sites, whose links `links`
  // knows (faults on them drop or delay what its readers get); call before creating readers.
  void set_links(std::shared_ptr<LinkFilter> links, std::string site) {
    links_ = std::move(links);
    site_ = std::move(site);
  }
  LinkFilter* links() const { return links_.get(); }
  const std::string& site() const { return site_; }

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
  // Creates the DDS writer of a (scoped) topic of the type `make_type` makes, and tracks it: what
  // every writer<T>() does whatever the type. Throws BusError.
  std::shared_ptr<WriterSeq> open_writer(const TopicInfo& info, TypeFactory make_type, const std::string& source_id,
                                         bool tracked);
  // Creates the DDS reader of a (scoped) topic of type `type` (owned from here on) that `inbox`
  // listens to, and tracks it: what every reader<T>() and raw_reader() does whatever the type.
  // Throws BusError.
  void open_reader(const TopicInfo& info, eprosima::fastdds::dds::TopicDataType* type, detail::InboxCore& inbox,
                   bool raw, bool best_effort = false);
  // Deletes the DDS entity of a writer or reader and forgets it.
  void forget_writer(const std::shared_ptr<WriterSeq>& writer);
  void forget_reader(detail::InboxBase* inbox);
  // Deletes every typed writer and reader made on this participant and leaves their handles
  // (Writer<T>, Reader<T>) inert: their reset() and destructors no longer touch the participant,
  // so a component need not release its endpoints itself. The host calls it after a component's
  // shutdown(); the destructor does too.
  void release_endpoints();
  eprosima::fastdds::dds::DataWriterQos writer_qos(const TopicInfo& topic);
  eprosima::fastdds::dds::DataReaderQos reader_qos(const TopicInfo& topic, bool best_effort = false);

 private:
  int domain_id_;
  std::string name_;
  std::unique_ptr<Clock> own_clock_;
  const Clock* clock_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::string pool_key_;  // non-empty: kept for reuse when this Participant goes
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  std::map<std::string, bool, std::less<>> type_raw_;  // type name -> registered raw
  BusCounters counters_;
  std::optional<Ports> ports_;
  std::string ports_owner_;
  Drive drive_;
  RejectSink reject_sink_;
  std::shared_ptr<LinkFilter> links_;
  std::string site_;
  std::string vehicle_;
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

}  // namespace devre
