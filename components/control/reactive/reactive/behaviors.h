#pragma once
// The reactive layer's behaviours without DDS: each is a rule base (RuleBase) plus the goal
// parameters of its kind; the layer turns the navigation estimate into each behaviour's inputs,
// asks the enabled ones for proposals, merges them (coordinate) and makes the set point.
//
// Kinds and their parameters (defaults in brackets; a required one has none):
//   keep_heading  heading_deg                       feeds heading_error_deg
//   keep_depth    depth_m, tolerance_m [0.3]        feeds depth_error_m; "reached" once within
//                                                   tolerance_m of depth_m (it keeps holding)
//   go_to_point   x_m, y_m, speed_mps [1.0], radius_m [1.0]
//                                                   feeds bearing_error_deg, distance_m,
//                                                   speed_goal_mps; within radius_m of the goal
//                                                   it is "reached": it then proposes nothing
//                                                   (no surge, no turn: the vehicle coasts to
//                                                   rest; the low level has no position loop)
//   surface       tolerance_m [0.2]                 feeds only the common inputs; "reached" at
//                                                   depth <= tolerance_m (a safety behaviour:
//                                                   give it dominant: true)
// Every kind also feeds depth_m and speed_mps.

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "reactive/coordinator.h"
#include "reactive/rule_base.h"

namespace devre::reactive_core {

struct NavSample {
  double x_m = 0, y_m = 0, depth_m = 0, heading_deg = 0, speed_mps = 0;
};

struct KindSpec {
  std::map<std::string, std::optional<double>> params;  // name -> default (nullopt: required)
  std::set<std::string> feeds;                           // inputs it computes
};
const std::map<std::string, KindSpec>& behavior_kinds();

struct BehaviorConfig {
  std::string name, kind;
  std::filesystem::path rules;
  double priority = 1.0;
  bool dominant = false;
  bool enabled = true;
  std::map<std::string, double> params;
};

// Reads one behaviour's scenario section (kind, rules, priority, dominant, enabled and the
// kind's parameters); `rules_dir` is where rules: paths are relative to and where
// <kind>.fll is looked for by default. Throws ConfigError.
BehaviorConfig read_behavior(const std::string& name, const ConfigNode& section, const std::filesystem::path& rules_dir);

class Behavior {
 public:
  // Loads the rule base and checks that it names only inputs its kind feeds. Throws ConfigError.
  explicit Behavior(BehaviorConfig config);
  const BehaviorConfig& config() const { return config_; }
  bool enabled() const { return config_.enabled; }
  bool reached() const { return reached_; }
  // True once, at the proposal in which the behaviour's goal was first reached (since it was
  // enabled or given a new goal): the monitor's event.
  bool just_reached() const { return just_reached_; }

  // Changes enable, priority and parameters (already validated by check_update).
  void update(bool enabled, double priority, const std::map<std::string, double>& params);
  // Why these parameters cannot be applied ("" if they can): an unknown key, a negative radius.
  std::string check_update(const std::map<std::string, double>& params) const;

  // Its proposal for this navigation sample (activation 0 when disabled).
  Proposal propose(const NavSample& nav);
  const Proposal& last() const { return last_; }

 private:
  BehaviorConfig config_;
  RuleBase rules_;
  Proposal last_;
  bool reached_ = false;
  bool just_reached_ = false;
};

// The set point of one cycle: an axis is active when some behaviour decided it.
struct SetpointOut {
  std::optional<double> heading_deg, depth_m, surge_mps;
};
SetpointOut make_setpoint(const std::map<std::string, Decision>& decisions, const NavSample& nav);

}  // namespace devre::reactive_core
