#include "other_vehicles.h"

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"

namespace devre {

void OtherVehicles::configure(const ComponentConfig& config) {
  others_.clear();
  if (config.scenario == nullptr || config.vehicle.empty()) return;
  for (const auto& other : config.scenario->vehicles()) {
    if (other.name == config.vehicle) continue;
    if (!other.vehicle) other.node.fail("vehicle", config.name + " needs every vehicle's hull: " + other.name + " has no vehicle file");
    others_.push_back({other.name, dynamics::HullBox(dynamics::load_vehicle(*other.vehicle).dimensions_m), {}, {}});
  }
}

void OtherVehicles::activate(Context& ctx) {
  for (auto& o : others_) {
    o.state_in = ctx.bus().reader(topics::of_vehicle(topics::kSimState, o.vehicle), 4);
    o.eta.reset();
  }
}

void OtherVehicles::take() {
  for (auto& o : others_) {
    const auto states = o.state_in.take();
    if (states.empty()) continue;
    const auto& p = states.back().position_E_m();
    const auto& q = states.back().orientation();
    dynamics::Vector6d eta;
    eta << p.x(), p.y(), p.z(), q.roll_rad(), q.pitch_rad(), q.yaw_rad();
    o.eta = eta;
  }
}

std::vector<std::pair<const dynamics::HullBox*, dynamics::Vector6d>> OtherVehicles::posed() const {
  std::vector<std::pair<const dynamics::HullBox*, dynamics::Vector6d>> out;
  for (const auto& o : others_) {
    if (o.eta) out.emplace_back(&o.hull, *o.eta);
  }
  return out;
}

const std::string& OtherVehicles::name_of(const dynamics::HullBox* hull) const {
  static const std::string kNone;
  for (const auto& o : others_) {
    if (&o.hull == hull) return o.vehicle;
  }
  return kNone;
}

}  // namespace devre
