#include "scenario_mission.h"

#include <map>
#include <memory>

#include "dynamics/vehicle_params.h"
#include "world/world_file.h"

namespace devre {

execution_core::MissionChecks mission_checks(const Scenario& scenario) {
  execution_core::MissionChecks checks;
  // The reactive layer's behaviours (name -> kind), from its section in this scenario.
  for (const auto& c : scenario.instances()) {
    if (c.kind != "reactive") continue;
    std::map<std::string, std::string> known;
    if (auto b = c.section.find("behaviors")) {
      for (const auto& [name, node] : b->entries()) known[name] = node.string_or("kind", name);
    }
    checks.known_behaviors = known;
  }
  if (scenario.world()) {
    auto map = std::make_shared<world::HeightMap>(world::load_world(*scenario.world()).map);
    checks.bottom_m = [map](double x, double y) { return map->depth_at(x, y); };
    checks.inside_terrain = [map](double x, double y, double z) {
      const auto bottom = map->depth_at(x, y);
      return bottom && *bottom < z;  // the bottom (or the pier's top, above the surface) is above it
    };
  }
  if (scenario.vehicle()) {
    const auto vehicle = dynamics::load_vehicle(*scenario.vehicle());
    checks.max_depth_m = vehicle.max_depth_m;
    checks.max_depth_from = scenario.vehicle()->file().filename().string() + ": max_depth_m";
  }
  return checks;
}

execution_core::Mission load_scenario_mission(const Scenario& scenario, const std::string& who,
                                              const execution_core::MissionChecks& checks) {
  return execution_core::read_mission(scenario.require_mission(who), checks);
}

execution_core::Mission load_scenario_mission(const Scenario& scenario, const std::string& who) {
  return load_scenario_mission(scenario, who, mission_checks(scenario));
}

}  // namespace devre
