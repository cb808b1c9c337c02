#include "scenario_mission.h"

#include <map>
#include <memory>

#include "dynamics/vehicle_params.h"
#include "world/world_file.h"

namespace devre {

execution_core::MissionChecks mission_checks(const ComponentConfig& who) {
  const Scenario& scenario = *who.scenario;
  execution_core::MissionChecks checks;
  // The reactive layer's behaviours (name -> kind), from its section in this scenario (its
  // vehicle's, in a fleet).
  for (const auto& c : scenario.instances()) {
    if (c.kind != "reactive" || c.vehicle != who.vehicle) continue;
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
  if (const auto& file = scenario.vehicle_of(who)) {
    const auto vehicle = dynamics::load_vehicle(*file);
    checks.max_depth_m = vehicle.max_depth_m;
    checks.max_depth_from = file->file().filename().string() + ": max_depth_m";
  }
  return checks;
}

execution_core::Mission load_scenario_mission(const ComponentConfig& who, const execution_core::MissionChecks& checks) {
  return execution_core::read_mission(who.scenario->require_mission(who), checks);
}

execution_core::Mission load_scenario_mission(const ComponentConfig& who) {
  return load_scenario_mission(who, mission_checks(who));
}

}  // namespace devre
