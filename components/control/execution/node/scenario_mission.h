#pragma once
// The scenario's mission, read once with every check the scenario allows (execution_core's
// MissionChecks): the reactive layer's behaviour instances from its section, the world's terrain,
// and the vehicle file's maximum operating depth. The execution and deliberative layers and the
// track log read the mission through this, so all of them run the mission `devre check` accepted.

#include "devre/runtime/scenario.h"
#include "execution/mission.h"

namespace devre {

execution_core::MissionChecks mission_checks(const Scenario& scenario);
// The scenario's mission (require_mission: an error naming `who` when it has none), checked.
execution_core::Mission load_scenario_mission(const Scenario& scenario, const std::string& who);
// The same with checks already made (a layer that keeps them, to check what comes later).
execution_core::Mission load_scenario_mission(const Scenario& scenario, const std::string& who,
                                              const execution_core::MissionChecks& checks);

}  // namespace devre
