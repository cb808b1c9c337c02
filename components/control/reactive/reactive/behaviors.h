#pragma once
// The reactive layer's behaviours without DDS: each is a rule base (RuleBase) plus the goal
// parameters of its kind; the layer turns the navigation estimate, the sonar and the joystick
// into each behaviour's inputs, asks the enabled ones for proposals, merges them (coordinate)
// and makes the set point.
//
// Kinds and their parameters (defaults in brackets; a required one has none):
//   keep_heading  heading_deg                       feeds heading_error_deg
//   keep_depth    depth_m, tolerance_m [0.3]        feeds depth_error_m; "reached" once within
//                                                   tolerance_m of depth_m (it keeps holding)
//   go_to_point   x_m, y_m, depth_m [none], speed_mps [1.0], radius_m [1.0]
//                                                   feeds bearing_error_deg, distance_m,
//                                                   speed_goal_mps, depth_error_m (0 without a
//                                                   goal depth, and then no opinion on the
//                                                   depth); within radius_m of the goal (in 3D
//                                                   with a goal depth)
//                                                   it is "reached": it then proposes nothing
//                                                   (no surge, no turn: the vehicle coasts to
//                                                   rest; the low level has no position loop)
//   surface       tolerance_m [0.2],                feeds only the common inputs; "reached" at
//                 floating_depth_m [0]              depth <= floating_depth_m + tolerance_m
//                                                   (floating_depth_m: what navigation reads
//                                                   when the vehicle floats; GARBI 0.45 m); a
//                                                   safety behaviour: give it dominant: true
//   avoid_obstacle distance_m [3.0]                 feeds clearance_{forward,port,starboard}_m
//                                                   (each sonar range minus distance_m) and
//                                                   side_balance_m (starboard minus port range);
//                                                   a safety behaviour (dominant: true)
//   follow_wall   standoff_m [3.0], side [1: starboard, -1: port], speed_mps [0.8],
//                 window_s [3.0], acquire_m [2 x standoff: echoes further away are no wall]
//                                                   feeds standoff_error_m, wall_angle_deg,
//                                                   range_forward_m, speed_goal_mps from the
//                                                   side sonar's wall (wall_tracker.h). Its
//                                                   rules are written for a wall on starboard
//                                                   (turn_deg > 0: towards the wall); on port the
//                                                   behaviour mirrors the turn. Until the side
//                                                   sonar has seen a wall it has no opinion on
//                                                   the turn (the heading it has, or another
//                                                   behaviour, brings it to one)
//   teleop        (none)                            feeds deadman (1 while the operator holds
//                                                   it and samples keep coming, else 0),
//                                                   joy_surge, joy_yaw, joy_heave in [-1, 1]
// Every kind also feeds depth_m and speed_mps, and takes timeout_s [0: none]: enabled that long
// (since enabled or given a new goal) without reaching its goal, it times out, once.
// A behaviour fed by the sonar proposes nothing while the readings it needs are stale.
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "devre/behaviors.h"
#include "devre/runtime/config.h"
#include "reactive/coordinator.h"
#include "reactive/rule_base.h"
#include "reactive/wall_tracker.h"

namespace devre::reactive_core {

struct NavSample {
  double x_m = 0, y_m = 0, depth_m = 0, heading_deg = 0, speed_mps = 0;
};

// The latest reading of one sonar transducer.
struct Echo {
  bool fresh = false;     // younger than the sonar's staleness limit
  bool fresh_reading = false;  // a reading new since the last cycle
  enum Status { kEcho, kNoEcho, kBlanked } status = kNoEcho;
  double range_m = 0, min_range_m = 0.3, max_range_m = 30;
  double mount_x_m = 0, mount_y_m = 0, axis_x = 1, axis_y = 0;  // in {G}, horizontal
  double t_s = 0;         // its stamp
  // The range the rules see: the echo's, the maximum when nothing echoes, the minimum when blanked.
  double seen_m() const { return status == kEcho ? range_m : status == kNoEcho ? max_range_m : min_range_m; }
};

// The operator's joystick (hmi/teleop); held: the deadman is held and samples keep coming.
struct Joystick {
  bool held = false;
  double surge = 0, sway = 0, heave = 0, yaw = 0;
};

// Everything a behaviour may be fed in one cycle.
struct Perception {
  double t_s = 0;  // the scenario clock
  NavSample nav;
  Echo forward, port, starboard, down;
  Joystick joystick;
};

// The kinds and their parameters: the mission-to-behaviour contract's (devre/behaviors.h).
using KindSpec = behaviors::KindSpec;
inline const std::map<std::string, KindSpec, std::less<>>& behavior_kinds() { return behaviors::kinds(); }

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
  // True once, at the proposal in which timeout_s passed without the goal reached.
  bool just_timed_out() const { return just_timed_out_; }
  // The sonar readings it needs are stale: it sat out this cycle.
  bool starved() const { return starved_; }

  // Changes enable, priority and parameters (already validated by check_update).
  void update(bool enabled, double priority, const std::map<std::string, double>& params);
  // Why these parameters cannot be applied ("" if they can): an unknown key, a negative radius.
  std::string check_update(const std::map<std::string, double>& params) const;

  // Its proposal for this cycle (activation 0 when disabled or starved).
  Proposal propose(const Perception& in);
  Proposal propose(const NavSample& nav) { return propose(Perception{0.0, nav, {}, {}, {}, {}, {}}); }
  const Proposal& last() const { return last_; }

 private:
  BehaviorConfig config_;
  RuleBase rules_;
  Proposal last_;
  bool reached_ = false;
  bool just_reached_ = false;
  bool just_timed_out_ = false, timed_out_ = false, starved_ = false;
  std::optional<double> since_s_;  // when the current goal started (first cycle enabled)
  WallTracker wall_;
};

// The set point of one cycle: an axis is active when some behaviour decided it.
struct SetpointOut {
  std::optional<double> heading_deg, depth_m, surge_mps;
};
SetpointOut make_setpoint(const std::map<std::string, Decision>& decisions, const NavSample& nav);

}  // namespace devre::reactive_core
