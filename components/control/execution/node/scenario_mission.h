#pragma once
// The scenario's mission, read once with every check the scenario allows (execution_core's
// MissionChecks): the reactive layer's behaviour instances from its section, the world's terrain,
// and the vehicle file's maximum operating depth. The execution and deliberative layers and the
// track log read the mission through this, so all of them run the mission `devre check` accepted.

#include "devre/runtime/scenario.h"
#include "execution/mission.h"

namespace devre {

// The checks for the mission of `who` (an instance of a scenario; in a fleet, its vehicle's).
execution_core::MissionChecks mission_checks(const ComponentConfig& who);
// The mission of `who` (its vehicle's, else the scenario's; require_mission: an error naming it
// when there is none), checked.
execution_core::Mission load_scenario_mission(const ComponentConfig& who);
// The same with checks already made (a layer that keeps them, to check what comes later).
execution_core::Mission load_scenario_mission(const ComponentConfig& who, const execution_core::MissionChecks& checks);

}  // namespace devre
