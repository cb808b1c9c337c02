#include "devre/runtime/bus.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <mutex>

#include "devre/runtime/embedded.h"
#include "devre/runtime/shm.h"

namespace devre {

using eprosima::fastdds::dds::DomainParticipantFactory;

Network parse_network(const std::string& name) {
  if (name == "local") return Network::kLocal;
  if (name == "lab") return Network::kLab;
  throw std::invalid_argument("unknown network '" + name + "' (allowed: local, lab)");
}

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

Participant::Participant(int domain_id, const std::string& name, Network network, const Clock* clock,
                         eprosima::fastdds::dds::DomainParticipantListener* listener)
    : domain_id_(domain_id), name_(name) {
  load_qos_profiles();
  if (clock == nullptr) {
    own_clock_ = std::make_unique<RealTimeClock>();
    clock = own_clock_.get();
  }
  clock_ = clock;
  const std::string profile =
      network == Network::kLocal ? "devre.participant.local" : "devre.participant.lab";
  auto* factory = DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw BusError("participant profile " + profile + " missing from the QoS profiles");
  }
  qos.name(name);
  participant_ = factory->create_participant(
      static_cast<eprosima::fastdds::dds::DomainId_t>(domain_id), qos, listener,
      listener != nullptr ? eprosima::fastdds::dds::StatusMask::all() : eprosima::fastdds::dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw BusError("cannot create DDS participant '" + name + "' on domain " + std::to_string(domain_id));
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw BusError("cannot create publisher/subscriber for participant '" + name + "'");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

eprosima::fastdds::dds::Topic* Participant::topic(const TopicInfo& info,
                                                  eprosima::fastdds::dds::TypeSupport type) {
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
  return t;
}

}  // namespace devre

namespace devre {

eprosima::fastdds::dds::DataWriter* Participant::raw_writer(const TopicInfo& info) {
  auto* t = topic(info, eprosima::fastdds::dds::TypeSupport(new RawPubSubType(std::string(info.type_name))));
  auto* w = publisher_->create_datawriter_with_profile(t, std::string(info.profile));
  if (w == nullptr) throw BusError("cannot create raw writer for " + std::string(info.name));
  return w;
}

Reader<RawSample> Participant::raw_reader(const TopicInfo& info, std::size_t capacity, Wakeup* wakeup) {
  auto* t = topic(info, eprosima::fastdds::dds::TypeSupport(new RawPubSubType(std::string(info.type_name))));
  auto inbox = std::make_unique<detail::Inbox<RawSample>>(capacity, counters_, wakeup);
  auto* r = subscriber_->create_datareader_with_profile(t, std::string(info.profile), inbox.get(),
                                                        eprosima::fastdds::dds::StatusMask::all());
  if (r == nullptr) throw BusError("cannot create raw reader for " + std::string(info.name));
  return Reader<RawSample>(*this, r, std::move(inbox));
}

}  // namespace devre
