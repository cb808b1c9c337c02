#pragma once
// reactive: the reactive layer of O2CA2 (paper section 5.2): behaviours with fuzzy rules, merged
// by the cooperative coordinator into the one set point, monitors that recognise situations and
// raise mission/events, event handlers with the pre-programmed reactions, and deadline timers.
//
//   reads   nav/state, sensors/sonar, hmi/teleop (the teleop behaviour), sensors/bottle
//           (the bottle monitor), control/behaviors (enable/disable, priority, parameters)
//   writes  control/setpoint, control/behavior_status (at rate_hz), mission/events
//   params  rate_hz           [Hz], default 10
//           rules_dir         where the rule files are, relative to the scenario file; default
//                             rules/ beside the scenario
//           behaviors         {NAME: {kind, rules, priority, dominant, enabled, timeout_s,
//                             <kind's parameters>}}: kinds and parameters in reactive/behaviors.h;
//                             rules default <kind>.fll
//           sonar             {forward, port, starboard, down}: the transducer index of each
//                             (SonarRange.transducer), default 0, 1, 2, 3 (the vehicle file's
//                             order); stale_s: a reading older than this is none, default 1;
//                             echo_gate {jump_m, window, confirm, max_gap_s}: an echo far beyond
//                             the transducer's recent ones is held back as a multipath glitch and
//                             the behaviours keep the previous reading (sensors/echo_gate.h)
//           teleop_timeout_s  joystick samples older than this: deadman released, default 0.3
//           monitors          obstacle_m     a forward sonar echo closer than this raises
//                                            EVENT_OBSTACLE (again once it is 1 m further);
//                                            default: no obstacle monitor
//                             nav_stale_s    nav/state silent this long raises
//                                            EVENT_SENSOR_STALE, default 1
//                             bottle_low_bar the air bottle below this raises EVENT_BOTTLE_LOW;
//                                            default: no bottle monitor
//                             (the sonar, once heard, silent for sonar.stale_s raises
//                             EVENT_SENSOR_STALE too)
//           on                event handlers: {EVENT: {enable: [NAME...], disable: [NAME...]}}
//                             with EVENT one of position_reached, depth_reached, timeout,
//                             obstacle, sensor_stale, bottle_low (e.g. obstacle -> avoid,
//                             bottle_low -> surface); a reaction takes effect from the next cycle
// Monitors: EVENT_POSITION_REACHED when a go_to_point comes within its radius,
// EVENT_DEPTH_REACHED when a keep_depth comes within its tolerance (or a surface reaches the
// surface), once per goal; EVENT_TIMEOUT when a behaviour with timeout_s has not reached its
// goal that long after it was enabled (or given a new goal), once.
// A behaviour command is the complete set (a behaviour not listed is turned off) and says each
// listed behaviour's whole goal (a parameter it leaves out takes the scenario's value); one naming an
// unknown behaviour or parameter, or a bad value, is rejected and counted as a whole, and the
// configuration in force stays. While nav/state is stale no set point is written (the low level
// then holds nothing: its own set-point timeout applies).

#include <map>
#include <optional>
#include <vector>

#include "devre/runtime/node.h"
#include "reactive/behaviors.h"
#include "reactive/monitors.h"
#include "sensors/echo_gate.h"

namespace devre {

class ReactiveComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void shutdown() override;

 private:
  void apply(Context& ctx, const control::BehaviorCommand& command);
  void raise(Context& ctx, mission::EventKind kind, const std::string& detail);
  void react(mission::EventKind kind);
  void read_sonar(Context& ctx);
  void run_monitors(Context& ctx);
  struct Reaction {
    std::vector<std::string> enable, disable;
  };

  std::vector<reactive_core::BehaviorConfig> configs_;
  std::vector<reactive_core::Behavior> behaviors_;
  std::optional<nav::NavState> nav_;
  std::int64_t nav_seen_ns_ = 0;
  Reader<nav::NavState> nav_in_;
  Reader<control::BehaviorCommand> commands_in_;
  Reader<sensors::SonarRange> sonar_in_;
  Reader<control::Teleop> teleop_in_;
  Reader<sensors::BottlePressure> bottle_in_;
  Writer<control::Setpoint> setpoint_out_;
  Writer<control::BehaviorStatus> status_out_;
  Writer<mission::MissionEvent> events_out_;
  std::string task_id_;
  std::map<int, Reaction> on_;  // mission::EventKind -> reaction
  std::vector<mission::EventKind> pending_;  // raised this cycle, reacted to at its end

  // Sonar: transducer index per role, the latest reading of each and when it arrived.
  int sonar_index_[4] = {0, 1, 2, 3};  // forward, port, starboard, down
  reactive_core::Echo echoes_[4];
  sensors::EchoGateParams echo_gate_;  // sonar: {echo_gate: {...}}
  sensors::EchoGate gates_[4];         // one per role, reset at activation
  std::int64_t echo_seen_ns_[4] = {0, 0, 0, 0};
  std::int64_t sonar_stale_ns_ = 1'000'000'000;
  // Teleop.
  std::optional<control::Teleop> teleop_;
  std::int64_t teleop_seen_ns_ = 0, teleop_timeout_ns_ = 300'000'000;
  // Monitors (reactive/monitors.h).
  reactive_core::Monitors monitors_;
  std::optional<double> bottle_bar_;
};

}  // namespace devre
