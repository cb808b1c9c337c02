#pragma once
// Values put in place of a scenario's keys before the scenario is read, and faults added to its
// `faults:` list: one run of a campaign, its drawn values resolved (docs/CAMPAIGNS.md). As a file
// (`devre run SCENARIO --overrides FILE`):
//
//   set:                                   # dotted key paths of the scenario; a list's item by index
//     seed: 1234567
//     components.dynamics.disturbance.sigma_N: 12.5
//     components.setpoints.steps.1.depth_m: 3.2
//   faults:                                # appended to the scenario's own
//     - {device: compass1, kind: stuck, at_s: 43.5, for_s: 10}
//
// A set value is a scalar written in place of the scenario's, so a configuration error about it
// still names the scenario's file and line, with the value as run. The last key of a path may be
// new where its parent is a map (the component then checks it like any of its keys); every key
// before it must be in the scenario. No DDS.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "devre/runtime/config.h"

namespace devre {

struct Overrides {
  std::vector<std::pair<std::string, YAML::Node>> set;  // key path -> a scalar, or a map/list for a new key
  std::vector<YAML::Node> faults;

  bool empty() const { return set.empty() && faults.empty(); }
  // Reads an overrides file. Throws ConfigError.
  static Overrides load_file(const std::filesystem::path& path);
  // The file's text (YAML), with `comment` as its first lines.
  std::string to_yaml(const std::string& comment = "") const;
  // Applies them to a scenario's root. Throws ConfigError at `root` (the scenario) naming the
  // first key path that is not there.
  void apply(const ConfigNode& root) const;
};

// Whether the scenario has `key_path` (dotted; a list's item by index).
bool has_key_path(const ConfigNode& root, const std::string& key_path);

// A number as YAML text that reads back to the same double.
std::string exact_number(double v);

}  // namespace devre
