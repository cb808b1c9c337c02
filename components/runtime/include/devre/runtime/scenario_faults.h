#pragma once
// A scenario's faults (faults/faults.h), for the scenario parser, which checks them whole at load, and
// for a device, which takes its own. Header only: it needs the scenario library, which the fault
// core does not link.

#include "devre/runtime/scenario.h"
#include "faults/faults.h"

namespace devre::faults {

// Instance name -> component kind, of the scenario's sensors and actuators; and, in a scenario
// of two sites or more, each site's name -> kSiteKind (its link). A site may not share a device's
// name (the scenario refuses it).
inline std::map<std::string, std::string> scenario_devices(const Scenario& scenario) {
  std::map<std::string, std::string> devices;
  for (const auto& c : scenario.instances()) {
    if (c.role == Role::kSensor || c.role == Role::kActuator) devices[c.name] = c.kind;
  }
  if (scenario.sites().size() >= 2) {
    for (const auto& s : scenario.sites()) devices.emplace(s.name, kSiteKind);
  }
  return devices;
}

// The faults the scenario gives `device` (none without a faults: section).
inline std::vector<Fault> scenario_faults_of(const Scenario& scenario, const std::string& device) {
  std::vector<Fault> mine;
  if (const auto list = scenario.root().find("faults")) {
    for (auto& f : read_faults(*list, scenario_devices(scenario))) {
      if (f.device == device) mine.push_back(std::move(f));
    }
  }
  return mine;
}

}  // namespace devre::faults
