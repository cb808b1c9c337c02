#include "setpoints_component.h"

#include "devre/builtin.h"
#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"

namespace devre {

void SetpointsComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  auto keys = setpoints_core::ScheduleParams::config_keys();
  keys.push_back("rate_hz");
  s.allow_keys(keys);
  rate_hz_ = s.number_or("rate_hz", 5.0, {0.0, 100.0, true});
  // Set points no deeper than the vehicle's rating (its file's max_depth_m), one fact with the
  // mission checks.
  double max_depth_m = dynamics::kDeepestOceanM;
  if (config.scenario != nullptr && config.scenario->vehicle_of(config)) {
    max_depth_m = dynamics::load_vehicle(*config.scenario->vehicle_of(config)).max_depth_m;
  }
  schedule_.emplace(setpoints_core::ScheduleParams::from_config(s, max_depth_m));
}

void SetpointsComponent::activate(Context& ctx) {
  out_ = ctx.bus().writer(topics::kSetpoint, ctx.identity());
  start_ns_ = ctx.now_ns();
}

void SetpointsComponent::step(Context& ctx) {
  const setpoints_core::Setpoint at = schedule_->at(ns_to_s(ctx.now_ns() - start_ns_));
  control::Setpoint sp;
  sp.depth_active(true);
  sp.depth_m(at.depth_m);
  sp.heading_active(at.heading_deg.has_value());
  sp.heading_deg(at.heading_deg.value_or(0.0));
  sp.surge_active(at.surge_mps.has_value());
  sp.surge_mps(at.surge_mps.value_or(0.0));
  out_.write(sp);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::setpoints() { return std::make_unique<SetpointsComponent>(); }

}  // namespace devre
