#pragma once
// safety: the safety supervisor, onboard, above the mission (docs/SAFETY.md). Its rules and
// levels are the core's (safety/supervisor.h); this node reads what they need, publishes the level
// in force and acts on it.
//
//   reads   nav/state, sensors/sonar (downward beams: the altitude), sensors/bottle, sensors/leak,
//           system/health (heartbeats), safety/request (the operator's reset)
//   writes  safety/status (latched; at rate_hz and at every change: the thrusters stop when it
//           stops), mission/events (EVENT_SAFETY at every trip and reset), mission/request
//           (REQUEST_ABORT with the rule and why, when the level reaches ABORT)
//   params  rate_hz       [Hz], default 10
//           rules         {RULE: {level, for_s, ...}} (safety/supervisor.h); max_depth is always on,
//                         at the vehicle file's max_depth_m unless given
//           sonar_down_min  a sonar beam is downward when its axis' z component in {G} is at
//                         least this, default 0.7 (45 degrees off the vertical)
// EMERGENCY acts in the thrusters, which follow safety/status: they stop at EMERGENCY and when the
// supervisor falls silent (thrusters' safety_timeout_s), so a vehicle nobody watches stops.

#include <map>
#include <optional>

#include "devre/runtime/node.h"
#include "safety/supervisor.h"

namespace devre {

class SafetyComponent final : public Component {
  DEVRE_NODE_HOOKS;

  // For tests: the level in force.
  safety_core::Level level() const { return supervisor_ ? supervisor_->level() : safety_core::Level::kOk; }

 private:
  void publish(Context& ctx);

  std::vector<safety_core::Rule> rules_;
  double sonar_down_min_ = 0.7;
  std::optional<safety_core::Supervisor> supervisor_;
  safety_core::Inputs in_;
  struct Beam {
    std::optional<double> altitude_m;  // nullopt: no echo
    std::int64_t seen_ns;
  };
  std::map<int, Beam> down_;  // the downward transducers' latest altitudes
  bool can_abort_ = false;    // the scenario has a mission layer to abort
  bool aborted_ = false;  // the abort was asked of the mission since the last reset

  Reader<nav::NavState> nav_in_;
  Reader<sensors::SonarRange> sonar_in_;
  Reader<sensors::BottlePressure> bottle_in_;
  Reader<sensors::Leak> leak_in_;
  Reader<system::Health> health_in_;
  Reader<safety::SafetyRequest> request_in_;
  Writer<safety::SafetyStatus> status_out_;
  Writer<mission::MissionEvent> events_out_;
  Writer<mission::MissionRequest> abort_out_;
};

}  // namespace devre
