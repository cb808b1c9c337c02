#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/host.h"

namespace devre::cli {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;

// Collects what discovery reports: participants by GUID prefix, endpoints by topic.
class DiscoveryTable final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  struct TopicEntry {
    std::string type;
    std::map<GUID_t, GuidPrefix_t> writers;
    std::map<GUID_t, GuidPrefix_t> readers;
  };

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
      std::string name = info.info.m_participantName.to_string();
      for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
        if (it->first() == "devre.host") name += "@" + it->second();  // where it runs
      }
      names_[info.info.m_guid.guidPrefix] = name;
    }
  }
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.type = info.info.typeName().to_string();
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      t.writers.erase(info.info.guid());
    } else {
      t.writers[info.info.guid()] = info.info.guid().guidPrefix;
    }
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.type = info.info.typeName().to_string();
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    if (info.status == S::REMOVED_READER) {
      t.readers.erase(info.info.guid());
    } else {
      t.readers[info.info.guid()] = info.info.guid().guidPrefix;
    }
  }

  void print(std::ostream& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto who = [&](const std::map<GUID_t, GuidPrefix_t>& endpoints) {
      std::set<std::string> names;
      for (const auto& [guid, prefix] : endpoints) {
        auto it = names_.find(prefix);
        names.insert(it == names_.end() ? std::string("?") : it->second);
      }
      std::string s = std::to_string(endpoints.size());
      if (!names.empty()) {
        s += " (";
        bool first = true;
        for (const auto& n : names) {
          s += (first ? "" : ", ") + n;
          first = false;
        }
        s += ")";
      }
      return s;
    };
    std::size_t topic_w = 5, type_w = 4;
    for (const auto& [name, t] : topics_) {
      topic_w = std::max(topic_w, name.size());
      type_w = std::max(type_w, t.type.size());
    }
    out << std::left << std::setw(static_cast<int>(topic_w) + 2) << "TOPIC" << std::setw(static_cast<int>(type_w) + 2)
        << "TYPE" << "WRITERS | READERS\n";
    for (const auto& [name, t] : topics_) {
      if (t.writers.empty() && t.readers.empty()) continue;
      out << std::left << std::setw(static_cast<int>(topic_w) + 2) << name << std::setw(static_cast<int>(type_w) + 2)
          << t.type << who(t.writers) << " | " << who(t.readers) << '\n';
    }
  }

  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_.size();
  }

 private:
  std::mutex mutex_;
  std::map<GuidPrefix_t, std::string> names_;
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace

Action add_topics(CLI::App& app) {
  struct Options {
    double wait_s = 2.0;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--wait", o->wait_s, "listen to discovery this long before printing [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  o->bus.add_to(app);
  app.footer("Joins the domain as a silent participant, listens to discovery, and prints each topic\n"
             "with its type and the participants (components) that write and read it, each as\n"
             "name@host (the machine it runs on).");
  return [o] {
    DiscoveryTable table;
    {
      const auto tool = o->bus.tool_session("devre-topics", security::kObserver, &table);
      if (!tool) return 2;
      if (StopSignal::wait_for(std::chrono::milliseconds(static_cast<long>(o->wait_s * 1000))) != 0) return 0;
      table.print(std::cout);
    }
    return 0;
  };
}

}  // namespace devre::cli
