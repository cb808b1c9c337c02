#pragma once
// execution: the control execution layer of O2CA2 (paper section 5.2): runs the scenario's
// mission (execution/mission.h) as a finite state machine, entering each task with one
// control/behaviors command and leaving it on the reactive layer's events, its deadline or its
// duration.
//
//   reads   mission/events (the task in force's: its id), mission/request (start, pause,
//           resume, abort), nav/state (progress), mission/plan (the deliberative layer's
//           revisions: each taken at the next task boundary, never mid-task),
//           comms/acoustic_rx (the vehicle's modem's receptions: a wait_message task's end)
//   writes  control/behaviors (one command per state entered, the complete set, task_id = the
//           task), mission/status (at rate_hz: state, current task, elapsed, progress, history),
//           mission/events (EVENT_TASK_DONE / EVENT_TASK_FAILED when a task ends),
//           comms/acoustic_tx when the mission reports its position (report:) or a send task runs
//   params  rate_hz    [Hz], default 10
//           modem      the vehicle's acoustic modem (the acoustic component's name for it),
//                      default: the fleet's vehicle's name
//           autostart  start the mission at the first step, default true (false: wait for
//                      REQUEST_START)
// The mission is the scenario's `mission:` file. Its tasks' behaviours must be the reactive
// layer's (the scenario's reactive section, when it has one) and its waypoints in water (the
// scenario's world, when it has one): checked at configure, so `devre check` catches them.
// A request of a kind this layer does not take (add task, replan: the deliberative layer's) is
// left to it; a request out of place (resume while running) is logged and ignored.

#include <optional>

#include "devre/runtime/node.h"
#include "execution/executor.h"

namespace devre {

class ExecutionComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  void apply(Context& ctx, const execution_core::Step& step);
  void send(const std::string& to, std::vector<std::uint8_t> payload);

  bool autostart_ = true, autostarted_ = false;
  std::optional<execution_core::Mission> mission_;
  std::optional<execution_core::Executor> executor_;
  std::optional<nav::NavState> nav_;
  std::int64_t start_ns_ = 0;
  Reader<mission::MissionEvent> events_in_;
  Reader<mission::MissionPlan> plans_in_;
  std::uint32_t offered_revision_ = 0;
  Reader<mission::MissionRequest> requests_in_;
  Reader<nav::NavState> nav_in_;
  Writer<control::BehaviorCommand> commands_out_;
  Writer<mission::MissionStatus> status_out_;
  Writer<mission::MissionEvent> events_out_;
  std::string modem_;     // the vehicle's acoustic modem ("" = none)
  bool acoustic_ = false;  // the mission reports, sends or waits for messages
  Reader<comms::AcousticReception> acoustic_in_;
  Writer<comms::AcousticPacket> acoustic_out_;
};

}  // namespace devre
