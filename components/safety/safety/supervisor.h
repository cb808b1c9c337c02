#pragma once
// The safety supervisor's core, without DDS: rules over what the vehicle knows of itself (its
// navigation, its sonar, its bottle, its leak detector, its components' heartbeats), each with a
// response level, and the level in force. The `safety` component is the DDS shell around it.
//
//   rule               trips while                                         keys (besides level, for_s)
//   max_depth          the navigated depth is below depth_m                 depth_m (default: the
//                                                                           vehicle file's max_depth_m)
//   min_altitude       a downward sonar beam sees the bottom closer than    altitude_m
//                      altitude_m (range x the beam's vertical component)
//   cage               the navigated position is outside the polygon        polygon_m: [[x, y], ...]
//                      (world frame {E}, at least three corners)
//   nav_stale          nav/state is older than after_s (none yet: startup_s  after_s (1), startup_s (30),
//                      from the start), or its depth or position standard   max_depth_sigma_m,
//                      deviation exceeds a limit                            max_position_sigma_m (0: off)
//   sensor_faulted     navigation leaves one of `sensors` out of its fusion sensors (default: any)
//   bottle_low         the air bottle reads below min_bar                   min_bar
//   leak               the leak detector is wet
//   component_missing  a component's heartbeat is older than after_s, or   components, after_s (3),
//                      none came within startup_s of the supervisor's start  startup_s (30)
//   link_lost          the surface link's heartbeat (the console's, or the  component, after_s (10),
//                      component named) is older than after_s (likewise)    startup_s (30)
// Levels: warn (reported), abort (the mission aborts to its surface behaviour), emergency (all
// thrusters to zero: the vehicle floats up). A rule trips when its condition has held for_s
// (default 0), once each time it does (it trips again after it has cleared). The level in force is
// the highest of the trips since the last reset: it holds after they clear, until the operator
// resets it, which is refused while a rule holds.
// Heartbeat rules (component_missing, link_lost) age on the wall clock, as heartbeats come once a
// wall second; in lockstep a component cannot go missing without the clock stopping, so there
// they are not checked.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "devre/runtime/config.h"

namespace devre::safety_core {

enum class Level { kOk, kWarn, kAbort, kEmergency };
const char* to_string(Level level);  // "OK", "WARN", "ABORT", "EMERGENCY"

struct Point {
  double x_m, y_m;
};
// Whether p is inside the polygon (even-odd rule; a point on an edge counts as inside).
bool inside(const std::vector<Point>& polygon, Point p);

struct Rule {
  std::string name;                   // the rule kind, as above
  Level level = Level::kWarn;
  std::int64_t for_ns = 0;            // the condition must hold this long
  double limit = 0.0;                 // depth_m, altitude_m, min_bar
  std::int64_t after_ns = 0;          // nav_stale, component_missing, link_lost
  std::int64_t startup_ns = 0;        // nav_stale, component_missing, link_lost: the first sample's grace
  double max_depth_sigma_m = 0.0, max_position_sigma_m = 0.0;  // nav_stale, 0 = off
  std::vector<Point> polygon;         // cage
  std::vector<std::string> names;     // sensor_faulted's sensors, component_missing's components,
                                      // link_lost's component
};

// What the scenario says: the `rules:` map of the component's section. `components`: the
// scenario's instances (a rule naming another is an error); `vehicle_max_depth_m`: the vehicle
// file's, the default of max_depth (which is always on when known); `can_abort`: the scenario has
// a mission layer (execution) that an abort can hand the vehicle to. Throws ConfigError at the
// file, line and key.
std::vector<Rule> rules_from_config(const ConfigNode& rules, const std::set<std::string>& components,
                                    std::optional<double> vehicle_max_depth_m, bool can_abort);

// What the supervisor knows at one step. Scenario times unless said.
struct Inputs {
  std::int64_t now_ns = 0;
  std::int64_t wall_ns = 0;            // monotonic wall clock (heartbeat ages)
  bool lockstep = false;
  struct Nav {
    std::int64_t seen_ns;
    double x_m, y_m, depth_m;
    double depth_var_m2, position_var_m2;  // the larger of x's and y's
    std::vector<std::string> sensors_faulted;  // "compass1: stuck (...)"
  };
  std::optional<Nav> nav;
  std::optional<double> altitude_m;    // the closest downward sonar echo (fresh)
  std::optional<double> bottle_bar;
  std::optional<bool> leak;
  std::map<std::string, std::int64_t> heartbeat_wall_ns;  // component -> when last heard (wall)
};

struct Trip {
  std::string rule;
  Level level;
  std::int64_t since_ns;
  std::string detail;
};

class Supervisor {
 public:
  // started_wall_ns: when the supervisor started (a component never heard is missing after_s
  // after that); started_ns likewise on the scenario clock (nav/state).
  Supervisor(std::vector<Rule> rules, std::int64_t started_ns, std::int64_t started_wall_ns);

  // Evaluates every rule; returns the trips new at this step (empty: nothing new).
  std::vector<Trip> step(const Inputs& in);
  // Back to OK: refused (false, why) while a rule holds.
  bool reset(std::string& why);

  Level level() const { return level_; }
  const std::vector<Trip>& trips() const { return trips_; }  // since the last reset
  std::vector<std::string> active() const;                   // the rules holding now
  unsigned resets() const { return resets_; }
  const std::vector<Rule>& rules() const { return rules_; }

 private:
  // The rule's condition now, with why ("" = does not hold).
  std::string holds(const Rule& r, const Inputs& in) const;

  std::vector<Rule> rules_;
  std::int64_t started_ns_, started_wall_ns_;
  std::vector<std::optional<std::int64_t>> since_;  // per rule: when its condition began to hold
  std::vector<bool> tripped_;                       // per rule: tripped and still holding
  std::vector<bool> holding_;                       // per rule: held at the last step
  Level level_ = Level::kOk;
  std::vector<Trip> trips_;
  unsigned resets_ = 0;
};

}  // namespace devre::safety_core
