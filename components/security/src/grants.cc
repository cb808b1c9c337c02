// Who may do what (security/keystore.h): the grants of a scenario's components and of the tools,
// and the governance and permissions documents written from them.
#include <sstream>
#include <string>
#include <vector>

#include "devre/runtime/host.h"
#include "devre/runtime/scenario.h"
#include "devre/runtime/security.h"
#include "devre/runtime/topics.h"
#include "devre/text.h"
#include "security/keystore.h"

namespace devre::security {
namespace {

constexpr int kMaxDomain = 232;
std::string domains(int indent) {
  return std::string(static_cast<std::size_t>(indent), ' ') + "<domains><id_range><min>0</min><max>" +
         std::to_string(kMaxDomain) + "</max></id_range></domains>\n";
}

// A fleet's ports (docs/ARCHITECTURE.md, "A fleet"): a vehicle's component writes its vehicle's
// topics only and may read every vehicle's (a dynamics sees the others' hulls); what the fleet
// shares writes and reads the topics as declared and every vehicle's. Patterns and shared topics
// stay as they are.
std::vector<std::string> in_fleet(const std::vector<std::string>& names, const std::string& vehicle,
                                  const std::vector<std::string>& fleet, bool writes) {
  std::vector<std::string> out;
  for (const auto& n : names) {
    const TopicInfo* t = topics::find(n);
    if (t == nullptr || t->shared) {
      out.push_back(n);
      continue;
    }
    if (writes && !vehicle.empty()) {
      out.push_back(std::string(topics::of_vehicle(*t, vehicle).name));
      continue;
    }
    if (vehicle.empty()) out.push_back(n);
    for (const auto& v : fleet) out.push_back(std::string(topics::of_vehicle(*t, v).name));
  }
  return out;
}

}  // namespace

std::vector<Grant> tool_grants() {
  Ports operator_ports{topics::operator_topics(), {"*"}};
  // A fleet's vehicles' commands too (alpha/hmi/teleop): a permissions document's topic is a pattern.
  for (const auto& t : topics::operator_topics()) {
    if (!topics::find(t)->shared) operator_ports.writes.push_back("*/" + t);
  }
  operator_ports.writes.emplace_back(topics::kFaults.info.name);
  return {
      Grant{kObserver, "a tool that reads every topic and writes none (echo, topics, record, latency)", Ports{{}, {"*"}}},
      Grant{kOperator, "a tool that writes the operator's commands (pub, source, fault, safety)", operator_ports},
      Grant{kPlayer, "a tool that writes any topic (replay, emulate): give it to whoever may move the vehicle",
            Ports{{"*"}, {"*"}}},
  };
}

std::vector<Grant> grants_for(const Scenario& scenario, const ComponentRegistry& registry) {
  std::vector<Grant> out;
  const std::vector<std::string> fleet = scenario.vehicle_names();
  for (const auto& c : scenario.instances()) {
    Ports ports = registry.ports_of(c).merge(heartbeat_ports());
    if (!fleet.empty()) {
      ports.writes = in_fleet(ports.writes, c.vehicle, fleet, true);
      ports.reads = in_fleet(ports.reads, c.vehicle, fleet, false);
    }
    out.push_back(Grant{identity_name(c.name), "component (a " + c.kind + ")", ports});
  }
  // `devre console` hosts a console of its own beside any scenario.
  if (scenario.instance("console") == nullptr) {
    if (const auto* console = registry.find("console")) {
      Ports ports = console->ports;
      out.push_back(Grant{"console", "the console of devre console", ports.merge(heartbeat_ports())});
    }
  }
  out.push_back(Grant{kLockstepParticipant, "the host's lockstep protocol", lockstep_ports()});
  out.push_back(Grant{kLinksParticipant, "the host's link faults", links_ports()});
  for (auto& g : tool_grants()) out.push_back(std::move(g));
  return out;
}

std::string governance_xml(Protection protection) {
  auto rule = [](const std::string& expression, const char* kind, const char* meta) {
    return "        <topic_rule>\n"
           "          <topic_expression>" + xml_escape(expression) + "</topic_expression>\n"
           "          <enable_discovery_protection>true</enable_discovery_protection>\n"
           "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
           "          <enable_read_access_control>true</enable_read_access_control>\n"
           "          <enable_write_access_control>true</enable_write_access_control>\n"
           "          <metadata_protection_kind>" + std::string(meta) + "</metadata_protection_kind>\n"
           "          <data_protection_kind>" + std::string(kind) + "</data_protection_kind>\n"
           "        </topic_rule>\n";
  };
  std::string rules;
  if (protection == Protection::kSign) {
    // The first rule that matches a topic is its rule: the commands and the safety topics first.
    for (const auto& t : topics::all()) {
      if (t.profile == qos::kCommand || t.profile == qos::kSafety || t.name == topics::kSafetyStatus.info.name) {
        rules += rule(std::string(t.name), "ENCRYPT", "ENCRYPT");
      }
    }
    // Signed: the submessage (header and serialized sample) authenticated by its MAC, the sample in
    // clear. Not data_protection_kind SIGN: with it Fast DDS 2.9 never delivered a transient-local
    // sample written before its reader matched (system/faults at the start of virtual_depth: the
    // lockstep run stopped at its first tick, every run of four).
    rules += rule("*", "NONE", "SIGN");
  } else {
    rules = rule("*", "ENCRYPT", "ENCRYPT");
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- DEVRE's governance (devre security init): written by the tool, signed by the permissions CA. -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
    << domains(6)
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
    << rules
    << "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string permissions_xml(const Grant& grant, const std::string& not_before, const std::string& not_after) {
  auto topics = [](const char* what, const std::vector<std::string>& list) {
    std::string s;
    if (list.empty()) return s;
    s += std::string("        <") + what + ">\n          <topics>\n";
    for (const auto& t : list) s += "            <topic>" + xml_escape(t) + "</topic>\n";
    s += std::string("          </topics>\n        </") + what + ">\n";
    return s;
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- "
    << xml_escape(grant.name) << ": " << xml_escape(grant.what)
    << " (devre security add; drawn from its ports, components/registry.cc) -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\""
    << xml_escape(grant.name) << "\">\n"
    << "      <subject_name>CN=" << xml_escape(grant.name) << "</subject_name>\n"
    << "      <validity><not_before>" << not_before << "</not_before><not_after>" << not_after
    << "</not_after></validity>\n"
       "      <allow_rule>\n"
    << domains(8) << topics("publish", grant.ports.writes) << topics("subscribe", grant.ports.reads)
    << "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

}  // namespace devre::security
