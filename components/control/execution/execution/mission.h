#pragma once
// Missions as data (paper section 5.2, control execution layer): a plan is a finite state
// machine whose states are tasks. Entering a task turns a set of the reactive layer's behaviours
// on (one control/behaviors command, the complete set); leaving it is driven by the events the
// reactive layer's monitors and timers raise (done), failures and deadlines. No DDS.
//
// A mission file (scenarios/missions/*.yaml):
//   mission: NAME
//   start: TASK                       default: the first task
//   names: {goto, depth, wall, avoid, surface, teleop}   the reactive layer's behaviour instances
//                                     each kind uses; defaults: goto, depth, wall, avoid, up,
//                                     joystick
//   avoid_distance_m: D               avoid obstacle on (distance D) in goto tasks (along a wall
//                                     the wall follower keeps its standoff itself); default: off
//   fail_on: [sensor_stale, bottle_low]  events that fail the task in force (default both)
//   report: {to: MODEM, period_s: P, offset_s: O}  the mission's report task: while the mission
//                                     runs, the vehicle's position (navigated) goes to modem MODEM
//                                     every P s from O s after the start [0] (vehicles that share
//                                     a channel take turns: two reports at once collide)
//   tasks:
//     ID: {kind, <kind's keys>, timeout_s, on: {done: ID|end, failed: ID|abort, timeout: ID|abort}}
// Kinds and their keys (done when):
//   goto            x_m, y_m, depth_m, speed_mps [1], tolerance_m [1.5],  position reached
//                   free [false]: the deliberative layer may reorder a run of free gotos (its
//                   failure or timeout then skips it, by default, rather than abort)
//   dive            depth_m, tolerance_m [0.3]                            depth reached
//   surface         (none)                                                at the surface
//   circumnavigate  side (port | starboard), standoff_m [4], depth_m, speed_mps [0.8], and x_m,
//                   y_m, tolerance_m [1.5] of where to leave the wall      position reached, or
//                   duration_s without an end point                        duration
//   hold            depth_m, duration_s                                   duration
//   teleop          duration_s (depth_m: held meanwhile)                  duration
//   behaviors       behaviors: [{name, priority, parameters: {K: V}}], until: position_reached |
//                   depth_reached | duration (with duration_s)
//   send            to (a modem), text (at most 64 bytes)                 handed to the modem
//   wait_message    from (a modem), text [""]: what it must contain,      a packet from it
//                   depth_m (held meanwhile; default: the surface behaviour floats)   arrived
// Transitions default to: done -> the next task in the file (the last: end, the mission done),
// failed -> abort, timeout -> abort (the mission failed). timeout_s 0 is no deadline.
// Errors: ConfigError "FILE:LINE:COL: KEY: problem".

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace devre {
class ConfigNode;
}

namespace devre::execution_core {

inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
inline constexpr const char* kEnd = "end";      // transition target: the mission is done
inline constexpr const char* kAbort = "abort";  // transition target: the mission failed
inline constexpr std::size_t kMaxTextBytes = 64;  // a send task's text: one packet of the default modem

enum class TaskKind { kGoto, kDive, kSurface, kCircumnavigate, kHold, kTeleop, kBehaviors, kSend, kWaitMessage };
const char* to_string(TaskKind kind);

// What the executor reacts to (the reactive layer's mission/events, by kind).
enum class Event { kPositionReached, kDepthReached, kTimeout, kObstacle, kSensorStale, kBottleLow, kOperator };
const char* to_string(Event event);

struct Activation {
  std::string name;
  double priority = 1.0;
  std::map<std::string, double> params;
};

struct Task {
  std::string id;
  TaskKind kind = TaskKind::kGoto;
  double x_m = kNone, y_m = kNone, depth_m = kNone;
  double speed_mps = 1.0, tolerance_m = 1.5, standoff_m = 4.0, side = -1.0;
  double duration_s = 0.0, timeout_s = 0.0;
  std::optional<Event> done_on;  // none: done when duration_s has passed
  std::string on_done, on_failed = kAbort, on_timeout = kAbort;
  std::vector<Activation> behaviors;  // the command on entry: the complete set
  bool free = false;  // goto only: the planner may move it within its run of free tasks
  std::string peer;   // send: the modem it is for; wait_message: the modem it waits for
  std::string text;   // send: what it sends; wait_message: what the packet must contain
};

struct Mission {
  std::string id;
  std::string start;
  std::vector<Task> tasks;
  std::set<Event> fail_on{Event::kSensorStale, Event::kBottleLow};
  unsigned revision = 0;
  std::string depth_behavior = "depth", surface_behavior = "up";  // for pause (hold) and abort
  std::string report_to;        // the report task's modem; "" = no report
  double report_period_s = 0.0;
  double report_offset_s = 0.0;  // the first report this long after the start (a TDMA slot)
  const Task* find(const std::string& task_id) const;
};

// Reads a mission file. `known_behaviors`, when given, are the reactive layer's behaviour
// instances (name -> kind): a task that needs one that is not there is an error at its line.
// Checks: unknown kinds and keys, transitions to tasks that do not exist, tasks no transition
// reaches from the start, negative timeouts, (with `inside_terrain`) waypoints inside the world's
// terrain and (with `max_depth_m`) depths below the vehicle's rating. Throws ConfigError.
struct MissionChecks {
  std::optional<std::map<std::string, std::string>> known_behaviors;
  // true if (x, y, depth) is inside the terrain (below the bottom or within an obstacle).
  std::function<bool(double, double, double)> inside_terrain;
  // The terrain's bottom (or an obstacle's top) at (x, y), where the world knows it; the same
  // world as inside_terrain's, for the planner's cost.
  std::function<std::optional<double>(double, double)> bottom_m;
  // The vehicle's maximum operating depth (the vehicle file's max_depth_m): a task deeper than it
  // is an error at its depth_m, naming max_depth_from (where the limit was read).
  std::optional<double> max_depth_m;
  std::string max_depth_from;
};
Mission load_mission(const std::filesystem::path& file, const MissionChecks& checks = {});
// The go-to activation of a waypoint task (its behaviour instance `behavior`): the contract's
// x_m, y_m, depth_m (absolute), speed_mps and radius_m (the task's tolerance). The mission loader's
// and the deliberative layer's, for a waypoint an operator adds.
Activation goto_activation(const std::string& behavior, const Task& t);
// Why a waypoint cannot be reached ("" when it can): inside the terrain, or deeper than the
// vehicle's maximum operating depth.
std::string unreachable(const Task& t, const MissionChecks& checks);
Mission read_mission(const ConfigNode& root, const MissionChecks& checks = {});

}  // namespace devre::execution_core
