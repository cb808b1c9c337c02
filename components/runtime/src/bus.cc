#include "devre/runtime/bus.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>

#include "devre/runtime/dds.h"
#include "devre/runtime/embedded.h"
#include "devre/runtime/security.h"
#include "participant_ids.h"
#include "participant_pool.h"
#include "lab_network.h"
#include "devre/runtime/shm.h"

namespace devre {

using eprosima::fastdds::dds::DomainParticipantFactory;

void load_qos_profiles() {
  static std::once_flag once;
  std::call_once(once, [] {
    clean_stale_shm();
    const std::string_view xml = embedded_file("profiles.xml");
    if (DomainParticipantFactory::get_instance()->load_XML_profiles_string(xml.data(), xml.size()) !=
        ReturnCode_t::RETCODE_OK) {
      throw BusError("cannot load the embedded QoS profiles (idl/qos/profiles.xml)");
    }
  });
}

void Drive::taken(std::int64_t origin_ns, steady::time_point arrival) {
  std::lock_guard<std::mutex> lock(mutex_);
  origin_ns_ = std::max(origin_ns_, origin_ns);
  if (!pending_ || arrival > *pending_) pending_ = arrival;
}

std::int64_t Drive::on_write(std::int64_t stamp_ns) {
  if (!active()) return stamp_ns;
  std::lock_guard<std::mutex> lock(mutex_);
  if (pending_) {
    if (latencies_us_.size() >= 4096) latencies_us_.erase(latencies_us_.begin(), latencies_us_.begin() + 2048);
    latencies_us_.push_back(std::chrono::duration<double, std::micro>(steady::now() - *pending_).count());
    pending_.reset();
  }
  return origin_ns_;
}

std::vector<double> Drive::drain_latencies_us() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<double> out;
  out.swap(latencies_us_);
  return out;
}

void Wakeup::notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
  }
  cv_.notify_one();
}

bool Wakeup::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool notified = cv_.wait_until(lock, deadline, [this] { return pending_; });
  pending_ = false;
  return notified;
}

namespace {

// Deletes a data writer with an empty history. Fast DDS 2.9 releases a reliable writer's samples
// (RTPSWriter::deinit, from ~StatefulWriter) before it stops the writer's periodic heartbeat,
// which a reader proxy's nack-suppression event can restart meanwhile; a heartbeat in that window
// walks the released samples' sequence numbers looking for holes and never ends (seen: a
// lab_depth site spinning for minutes in add_gaps_for_holes_in_history_ while it deleted a
// writer). Cleared first, under the writer's lock, there is nothing to release; the samples were
// already sent, and nothing can repair them once the writer is gone.
void delete_writer(eprosima::fastdds::dds::Publisher* publisher, eprosima::fastdds::dds::DataWriter* writer) {
  std::size_t removed = 0;
  writer->clear_history(&removed);
  publisher->delete_datawriter(writer);
}

}  // namespace

Participant::Participant(int domain_id, const std::string& name, Network network, const Clock* clock,
                         eprosima::fastdds::dds::DomainParticipantListener* listener)
    : domain_id_(domain_id), name_(name) {
  load_qos_profiles();
  if (clock == nullptr) {
    own_clock_ = std::make_unique<RealTimeClock>();
    clock = own_clock_.get();
  }
  clock_ = clock;
  auto* factory = DomainParticipantFactory::get_instance();
  if (listener == nullptr) {
    pool_key_ = participant_pool::key(domain_id, name, network);
    participant_ = participant_pool::take(pool_key_);
  }
  if (participant_ == nullptr) {
    const char* profile = network == Network::kLab ? "devre.participant.lab" : "devre.participant.local";
    eprosima::fastdds::dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw BusError(std::string("participant profile ") + profile + " missing from the QoS profiles");
    }
    // DEVRE_SHM=0: no shared memory on this machine either, loopback UDP only. A process killed
    // (-9) while it writes into a reader's shared-memory port can leave that port unusable to every
    // writer, even to the reader's restarted successor that opens the same port (Fast DDS 2.9;
    // eProsima/Fast-DDS#5469, seen in crash_restart_test): where components are killed and
    // restarted, UDP costs a copy and is never poisoned.
    const char* shm = std::getenv("DEVRE_SHM");
    const bool no_shm = network == Network::kProcess || (network == Network::kLocal && shm != nullptr && std::string(shm) == "0");
    if (no_shm) {
      // Within one process (kProcess) Fast DDS delivers from writer to reader directly, and each
      // participant would zero a segment nobody uses.
      auto& transports = qos.transport().user_transports;
      transports.erase(std::remove_if(transports.begin(), transports.end(),
                                      [](const auto& t) {
                                        return std::dynamic_pointer_cast<
                                                   eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) != nullptr;
                                      }),
                       transports.end());
    }
    if (network != Network::kLab) participant_ids::probe_range(qos);  // a fleet's: more than 32 ids
    qos.name(name);
    // Which host this participant is on, for `devre topics` (discovery carries it to every peer).
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) == 0) qos.properties().properties().emplace_back("devre.host", host, true);
    if (network == Network::kLab) configure_lab_network(qos);
    try {
      security::apply(qos, name);
    } catch (const std::runtime_error& e) {
      throw BusError(e.what());
    }
    // One participant at a time per process: a lockstep run's components start their
    // participants from 14 threads at once, and about one start in 700 crashed inside Fast DDS 2.9
    // (like concurrent deletion, see ComponentHost's teardown). Creation is CPU-bound: serialised,
    // the 14 participants of virtual_depth still start in about 0.2 s on 2 cores.
    static std::mutex creation;
    std::lock_guard<std::mutex> one_at_a_time(creation);
    // The listener is for discovery, which no status mask gates. A mask with data_on_readers would
    // route every sample to the listener's (empty) on_data_on_readers instead of the readers'
    // on_data_available (DDS: the subscriber-level status takes precedence): nothing would arrive.
    const int id = participant_ids::take(qos);
    const std::uint64_t refused_before = security::refusals().count;
    // Secured, a participant without a listener of its own says whom it refused (security.h).
    auto* used = listener != nullptr || !security::settings().on() ? listener : security::refusal_listener();
    participant_ = factory->create_participant(static_cast<eprosima::fastdds::dds::DomainId_t>(domain_id), qos, used,
                                               eprosima::fastdds::dds::StatusMask::none());
    if (participant_ == nullptr) {
      participant_ids::give(id);
      const std::string why = security::error_since(refused_before);
      throw BusError("cannot create DDS participant '" + name + "' on domain " + std::to_string(domain_id) +
                     (why.empty() ? "" : " (identity " + security::identity_of(name) + " refused: " + why + ")"));
    }
    participant_ids::bind(participant_, id);
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    participant_ids::release(participant_);
    throw BusError("cannot create publisher/subscriber for participant '" + name + "'");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  release_endpoints();
  std::vector<eprosima::fastdds::dds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  for (auto* w : writers) delete_writer(publisher_, w);
  participant_->delete_contained_entities();
  // Kept for the next of its name: with nothing of this one's left (its types too, so that the
  // next may register a type raw where this one had it typed).
  for (const auto& [type, raw] : type_raw_) participant_->unregister_type(type);
  if (participant_pool::keep(pool_key_, participant_)) return;
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ids::release(participant_);
}

eprosima::fastdds::dds::Topic* Participant::topic(const TopicInfo& info,
                                                  eprosima::fastdds::dds::TypeSupport type) {
  // One participant registers a type name once: as bytes (raw) or as the generated type, not
  // both (the second would silently get the first's serializer).
  const bool raw = dynamic_cast<RawPubSubType*>(type.get()) != nullptr;
  const auto kind = type_raw_.find(std::string(info.type_name));
  if (kind != type_raw_.end() && kind->second != raw) {
    throw BusError("topic " + std::string(info.name) + ": type " + std::string(info.type_name) + " is already used " +
                   (kind->second ? "raw" : "typed") + " by this participant");
  }
  auto it = topics_.find(info.name);
  if (it != topics_.end()) return it->second;
  if (type.get_type_name() != info.type_name) {
    throw BusError("topic " + std::string(info.name) + " is declared with type " + std::string(info.type_name) +
                   " but registered as " + type.get_type_name());
  }
  type.register_type(participant_);
  auto* t = participant_->create_topic(std::string(info.name), type.get_type_name(),
                                       eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw BusError("cannot create topic " + std::string(info.name));
  topics_.emplace(std::string(info.name), t);
  type_raw_[std::string(info.type_name)] = raw;
  return t;
}

eprosima::fastdds::dds::DataWriter* Participant::raw_writer(const TopicInfo& declared) {
  const TopicInfo info = scoped(declared);
  auto* t = topic(info, eprosima::fastdds::dds::TypeSupport(new RawPubSubType(std::string(info.type_name))));
  const std::uint64_t refused = security::refusals().count;
  auto* w = publisher_->create_datawriter(t, writer_qos(info));
  if (w == nullptr) throw BusError(creation_failed("cannot create raw writer for " + std::string(info.name), refused));
  return w;
}

std::string Participant::creation_failed(const std::string& what, std::uint64_t refused_before) const {
  const std::string why = security::error_since(refused_before);
  return why.empty() ? what : what + " (identity " + security::identity_of(name_) + " refused: " + why + ")";
}

namespace {

// An endpoint outside its kind's ports is refused, whatever its QoS.
void require_port(bool allowed, const std::string& owner, const char* access, const TopicInfo& info) {
  if (!allowed) {
    throw BusError(owner + " may not " + access + " " + std::string(info.name) + ": not among its kind's ports (components/registry.cc)");
  }
}

void require_profile(ReturnCode_t found, const TopicInfo& info) {
  if (found != ReturnCode_t::RETCODE_OK) {
    throw BusError("QoS profile " + std::string(info.profile) + " missing (topic " + std::string(info.name) + ")");
  }
}

// Lockstep endpoints: nothing may be lost (reliable, keep all) and nothing may depend on wall
// time (no deadline, no liveliness lease): the scenario clock alone decides timeouts.
//
// Within one process Fast DDS delivers a best-effort sample to an intra-process reader inside
// write() itself: nothing can be lost, and it costs about 2 us where the reliable protocol costs
// about 15 us per reader (measured with `devre run --clock lockstep --profile`). So a lockstep
// run that is all in one process keeps its volatile topics best effort; latched topics stay
// reliable (their history reaches late joiners) and a run over several processes is reliable.
// Such a run's writers keep the last sample only: every reader in the process has it by the
// time write() returns, and a history kept whole grows by a sample each write, for nobody (a
// transient-local writer never lets one go): 28 MB over virtual_depth's 160 s, and its ticks 15%
// slower (bench_campaign.sh, docs/BENCHMARKS.md).
template <typename Qos>
void make_lockstep(Qos& q, bool in_process) {
  const bool latched = q.durability().kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  q.reliability().kind = in_process && !latched ? eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS
                                                : eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5, 0);
  q.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  if constexpr (std::is_same_v<Qos, eprosima::fastdds::dds::DataWriterQos>) {
    if (in_process) {
      q.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
    }
  }
  q.resource_limits().max_samples = 100000;
  q.resource_limits().max_samples_per_instance = 100000;
  q.resource_limits().allocated_samples = 4;
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  q.liveliness().kind = eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
}

}  // namespace

eprosima::fastdds::dds::DataWriterQos Participant::writer_qos(const TopicInfo& info) {
  require_port(!ports_ || ports_->allows_write(std::string(topics::declared_name(info.name))), ports_owner_, "write", info);
  eprosima::fastdds::dds::DataWriterQos q;
  require_profile(publisher_->get_datawriter_qos_from_profile(std::string(info.profile), q), info);
  if (lockstep_) {
    make_lockstep(q, lockstep_in_process_);
    q.liveliness().announcement_period = eprosima::fastrtps::c_TimeInfinite;
    // A sample written while the reader is still discovering this writer (the writer has matched
    // the reader, not yet the other way) is dropped by the reader and sent again only after the
    // writer's next heartbeat, 3 s by default: at start-up a lockstep site would wait that long.
    // 100 ms: lab_depth over three processes ran in 3.7 s (median of 4) against 4.6 s at 20 ms
    // (heartbeats and their acknowledgements to every remote reader, the surface site's recorder
    // reads every topic) and 4.2 s at 500 ms.
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
    // Fast DDS marks a sample sent to a remote reliable reader "underway" and, after the nack
    // suppression time, "unacknowledged" by a timed event; at the default of 0 that event fires
    // at once, so every write to a remote reader woke the participant's event thread (a quarter of
    // the simulator site's time in lab_depth). 50 ms, half the heartbeat period: one wake per
    // 50 ms per reader, and a sample lost in transit is still repaired at the next heartbeat.
    // lab_depth over three processes: 3.0-3.3 s against 4.1-4.2 s (interleaved runs; 20 and 100 ms
    // within the noise of 50).
    q.reliable_writer_qos().times.nackSupressionDuration = eprosima::fastrtps::Duration_t(0, 50'000'000);
  }
  return q;
}

eprosima::fastdds::dds::DataReaderQos Participant::reader_qos(const TopicInfo& info, bool best_effort) {
  require_port(!ports_ || ports_->allows_read(std::string(topics::declared_name(info.name))), ports_owner_, "read", info);
  eprosima::fastdds::dds::DataReaderQos q;
  require_profile(subscriber_->get_datareader_qos_from_profile(std::string(info.profile), q), info);
  if (lockstep_) make_lockstep(q, lockstep_in_process_);
  if (best_effort) q.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  return q;
}

void Participant::enable_lockstep(bool in_process) {
  std::lock_guard<std::mutex> lock(registry_mutex_);
  if (!writers_.empty() || !inboxes_.empty()) throw std::logic_error("enable_lockstep after creating endpoints");
  lockstep_ = true;
  lockstep_in_process_ = in_process;
}

void Participant::reject(const std::string& topic, const std::string& field, const std::string& why) {
  counters_.rejected.fetch_add(1, std::memory_order_relaxed);
  if (reject_sink_) reject_sink_(topic, field, why);
}

std::shared_ptr<WriterSeq> Participant::track_writer(const TopicInfo& info, const std::string& source_id,
                                                     bool tracked, eprosima::fastdds::dds::DataWriter* writer) {
  auto seq = std::make_shared<WriterSeq>();
  seq->topic = std::string(info.name);
  seq->source_id = source_id;
  seq->tracked = tracked;
  seq->dds.store(writer);
  std::lock_guard<std::mutex> lock(registry_mutex_);
  writers_.push_back(seq);
  writer_info_.emplace(std::string(info.name), info);
  return seq;
}

void Participant::track_reader(detail::InboxBase* inbox, eprosima::fastdds::dds::DataReaderListener* listener,
                               eprosima::fastdds::dds::DataReader* reader, const TopicInfo& info) {
  inbox->dds_reader.store(reader);
  std::lock_guard<std::mutex> lock(registry_mutex_);
  inboxes_.push_back(inbox);
  reader_info_[inbox] = {listener, info};
}

void Participant::forget_writer(const std::shared_ptr<WriterSeq>& writer) {
  {
    std::lock_guard<std::mutex> lock(registry_mutex_);
    writers_.erase(std::remove(writers_.begin(), writers_.end(), writer), writers_.end());
  }
  if (auto* w = writer->dds.exchange(nullptr)) delete_writer(publisher_, w);
}

void Participant::forget_reader(detail::InboxBase* inbox) {
  {
    std::lock_guard<std::mutex> lock(registry_mutex_);
    inboxes_.erase(std::remove(inboxes_.begin(), inboxes_.end(), inbox), inboxes_.end());
    reader_info_.erase(inbox);
  }
  if (auto* r = inbox->dds_reader.exchange(nullptr)) {
    r->set_listener(nullptr);
    subscriber_->delete_datareader(r);
  }
}

void Participant::release_endpoints() {
  std::vector<std::shared_ptr<WriterSeq>> writers;
  std::vector<detail::InboxBase*> inboxes;
  {
    std::lock_guard<std::mutex> lock(registry_mutex_);
    writers = writers_;
    inboxes = inboxes_;
  }
  for (const auto& w : writers) {
    forget_writer(w);
    w->released.store(true);
  }
  for (auto* inbox : inboxes) {
    forget_reader(inbox);
    inbox->released.store(true);
  }
}

void Participant::relax(const std::set<std::string, std::less<>>& relaxed, Endpoints which) {
  std::lock_guard<std::mutex> lock(registry_mutex_);
  for (auto& w : writers_) {
    if (which != Endpoints::kWriters || !w->tracked || !relaxed.count(w->topic)) continue;
    const TopicInfo& info = writer_info_.at(w->topic);
    auto qos = writer_qos(info);
    qos.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
    auto* fresh = publisher_->create_datawriter(topics_.at(std::string(info.name)), qos);
    if (fresh == nullptr) throw BusError("cannot recreate the writer of " + w->topic + " best effort");
    delete_writer(publisher_, w->dds.exchange(fresh));
  }
  for (auto* inbox : inboxes_) {
    if (which != Endpoints::kReaders || !inbox->tracked() || !relaxed.count(inbox->topic())) continue;
    const TrackedReader& tr = reader_info_.at(inbox);
    auto qos = reader_qos(tr.info);
    qos.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
    auto* old = inbox->dds_reader.load();
    old->set_listener(nullptr);
    subscriber_->delete_datareader(old);
    inbox->reset_matched();
    auto* fresh = subscriber_->create_datareader(topics_.at(std::string(tr.info.name)), qos, tr.listener,
                                                 eprosima::fastdds::dds::StatusMask::all());
    if (fresh == nullptr) throw BusError("cannot recreate the reader of " + inbox->topic() + " best effort");
    inbox->dds_reader.store(fresh);
  }
}

std::vector<system::WriterMark> Participant::writer_marks() const {
  std::lock_guard<std::mutex> lock(registry_mutex_);
  std::vector<system::WriterMark> out;
  for (const auto& w : writers_) {
    if (!w->tracked) continue;
    system::WriterMark m;
    m.topic(w->topic);
    m.source_id(w->source_id);
    m.seq(w->seq.load(std::memory_order_acquire));
    out.push_back(std::move(m));
  }
  return out;
}

std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>> Participant::endpoint_counts() const {
  std::lock_guard<std::mutex> lock(registry_mutex_);
  std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>> out;
  for (const auto& w : writers_) {
    if (w->tracked) ++out[w->topic].first;
  }
  for (const auto* r : inboxes_) {
    if (r->tracked()) ++out[r->topic()].second;
  }
  return out;
}

bool Participant::endpoints_matched(
    const std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>>& totals, std::string* why) const {
  std::lock_guard<std::mutex> lock(registry_mutex_);
  for (const auto& w : writers_) {
    if (!w->tracked) continue;
    const auto it = totals.find(w->topic);
    const std::uint32_t want = it == totals.end() ? 0 : it->second.second;
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w->dds.load()->get_publication_matched_status(st);
    if (static_cast<std::uint32_t>(st.current_count) < want) {
      if (why != nullptr) {
        *why = name_ + ": writer of " + w->topic + " matched " + std::to_string(st.current_count) + " of " +
               std::to_string(want) + " readers";
      }
      return false;
    }
  }
  for (const auto* r : inboxes_) {
    if (!r->tracked()) continue;
    const auto it = totals.find(r->topic());
    const std::uint32_t want = it == totals.end() ? 0 : it->second.first;
    if (r->matched() < want) {
      if (why != nullptr) {
        *why = name_ + ": reader of " + r->topic() + " matched " + std::to_string(r->matched()) + " of " +
               std::to_string(want) + " writers";
      }
      return false;
    }
  }
  return true;
}

bool Participant::wait_marks(const Marks& marks, std::chrono::steady_clock::time_point deadline, std::string* missing) {
  std::vector<detail::InboxBase*> inboxes;
  {
    std::lock_guard<std::mutex> lock(registry_mutex_);
    inboxes = inboxes_;
  }
  for (auto* inbox : inboxes) {
    if (!inbox->wait_marks(marks, deadline, missing)) {
      if (missing != nullptr) *missing = name_ + ": " + *missing;
      return false;
    }
  }
  return true;
}

}  // namespace devre
