#pragma once
// deliberative: the deliberative layer of O2CA2 (paper section 5.2), its own participant running
// beside the execution layer: keeps the plan (the scenario's mission, then its revisions) and
// re-plans it with the planner (execution/planner.h): the free waypoints in their cheapest order
// at the start, a waypoint an operator adds placed where it costs least, a free task that failed
// skipped and the rest re-ordered from where the vehicle is. Each revision goes out on
// mission/plan (revision + 1, the reason and the cost) and as EVENT_REPLANNED; the execution layer
// takes it at its next task boundary.
//
//   reads   mission/request (REQUEST_ADD_TASK: a TASK_GOTO with its target; REQUEST_REPLAN),
//           mission/status (the task in force), mission/events (EVENT_TASK_FAILED), nav/state
//   writes  mission/plan, mission/events (EVENT_REPLANNED)
//   params  rate_hz        [Hz], default 2
//           penalty_m      cost of a leg through the world's terrain [m], default 1000
//           clearance_m    under the keel of a leg [m], default 1
//           plan_at_start  re-plan once at the start (order the free waypoints), default true
//           goto_behavior  the reactive behaviour an added waypoint uses, default goto
// A request to add a task that is not a waypoint, repeats a task id, or lies inside the terrain
// is rejected and counted (the plan in force is untouched); one with a NaN never reaches here
// (the validated read).

#include <memory>
#include <optional>

#include "devre/runtime/node.h"
#include "execution/planner.h"

namespace devre {

class DeliberativeComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  void publish(Context& ctx, const execution_core::Replan& r);
  execution_core::Point3 where() const;

  bool plan_at_start_ = true, planned_at_start_ = false;
  std::string goto_behavior_ = "goto";
  execution_core::MissionChecks checks_;
  execution_core::CostModel cost_;
  std::optional<execution_core::Mission> plan_;
  std::string current_;
  std::optional<nav::NavState> nav_;
  Reader<mission::MissionRequest> requests_in_;
  Reader<mission::MissionStatus> status_in_;
  Reader<mission::MissionEvent> events_in_;
  Reader<nav::NavState> nav_in_;
  Writer<mission::MissionPlan> plan_out_;
  Writer<mission::MissionEvent> events_out_;
};

}  // namespace devre
