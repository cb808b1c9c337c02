#pragma once
// A mission (execution/mission.h) as the mission/plan topic's MissionPlan and back: the plan the
// deliberative layer publishes and the execution layer takes at its next task boundary.

#include "devre/runtime/topics.h"
#include "execution/mission.h"

namespace devre {

mission::MissionPlan to_idl(const execution_core::Mission& m, double cost_m, const std::string& reason);
execution_core::Mission from_idl(const mission::MissionPlan& plan);
execution_core::Task task_from_idl(const mission::Task& t);
mission::Task task_to_idl(const execution_core::Task& t);
// The core's event for a mission event kind, if it is one the executor reacts to.
std::optional<execution_core::Event> event_from_idl(mission::EventKind kind);
mission::EventKind event_to_idl(execution_core::Event event);

}  // namespace devre
