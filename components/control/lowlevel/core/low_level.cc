#include "lowlevel/low_level.h"

#include <cmath>
#include <utility>

#include "devre/units.h"

namespace devre::lowlevel_core {
namespace {

PidGains read_gains(const ConfigNode& section, const char* key, PidGains fallback) {
  auto node = section.find(key);
  if (!node) return fallback;
  node->allow_keys({"kp", "ki", "kd", "integral_band"});
  fallback.kp = node->number_or("kp", fallback.kp, Range::at_least(0.0));
  fallback.ki = node->number_or("ki", fallback.ki, Range::at_least(0.0));
  fallback.kd = node->number_or("kd", fallback.kd, Range::at_least(0.0));
  fallback.integral_band = node->number_or("integral_band", fallback.integral_band, Range::positive());
  return fallback;
}

std::vector<Thruster> thrusters_of(const dynamics::VehicleParams& vehicle) {
  std::vector<Thruster> out;
  for (const auto& t : vehicle.thrusters) {
    out.push_back({t.name, t.position_G_m, t.direction_G, t.gain_n_per_radps2, t.max_omega_radps});
  }
  return out;
}

}  // namespace

std::vector<std::string> LowLevelParams::config_keys() {
  return {"rate_hz", "depth", "heading", "surge", "sway", "mode", "teleop_timeout_s", "setpoint_timeout_s",
          "nav_timeout_s", "surge_feedforward"};
}

LowLevelParams LowLevelParams::from_config(const ConfigNode& s, const dynamics::VehicleParams& vehicle) {
  s.allow_keys(config_keys());
  LowLevelParams p;
  const std::string mode = s.choice_or("mode", "auto", {"auto", "teleop", "setpoints"});
  p.mode = mode == "teleop" ? Mode::kTeleop : mode == "setpoints" ? Mode::kSetpoints : Mode::kAuto;
  p.depth = read_gains(s, "depth", p.depth);
  p.heading = read_gains(s, "heading", p.heading);
  p.surge_feedforward = s.boolean_or("surge_feedforward", true);
  p.surge = read_gains(s, "surge", p.surge);
  p.sway = read_gains(s, "sway", p.sway);
  p.timeouts.teleop_ns = s_to_ns(s.number_or("teleop_timeout_s", 0.3, Range::positive()));
  p.timeouts.setpoint_ns = s_to_ns(s.number_or("setpoint_timeout_s", 2.0, Range::positive()));
  p.timeouts.nav_ns = s_to_ns(s.number_or("nav_timeout_s", 0.5, Range::positive()));
  p.surge_drag_linear = vehicle.damping_linear(0);
  p.surge_drag_quadratic = vehicle.damping_quadratic(0);
  p.thrusters = thrusters_of(vehicle);
  return p;
}

LowLevel::LowLevel(LowLevelParams params) : params_(std::move(params)), allocator_(params_.thrusters) {
  // Each loop may ask for what the thrusters can give along its axis, no more.
  const auto& lim = allocator_.axis_limits();
  params_.depth.output_limit = lim(2);
  params_.heading.output_limit = lim(5);
  params_.surge.output_limit = lim(0);
  params_.sway.output_limit = lim(1);
  depth_ = Pid(params_.depth);
  heading_ = Pid(params_.heading);
  surge_ = Pid(params_.surge);
  sway_ = Pid(params_.sway);
}

void LowLevel::reset_loops() {
  depth_.reset();
  heading_.reset();
  surge_.reset();
  sway_.reset();
}

Eigen::VectorXd LowLevel::stop() const {
  return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(params_.thrusters.size()));
}

LowLevelOutput LowLevel::step(const LowLevelInputs& in, double dt_s) {
  ArbiterInputs a;
  a.teleop_only = params_.mode == Mode::kTeleop;
  if (in.teleop && params_.mode != Mode::kSetpoints) {
    a.teleop_age_ns = in.teleop_age_ns;
    a.deadman = in.teleop->deadman;
  }
  if (in.nav) a.nav_age_ns = in.nav_age_ns;
  if (in.setpoint) a.setpoint_age_ns = in.setpoint_age_ns;
  const Arbitration decision = arbitrate(a, params_.timeouts);

  LowLevelOutput out;
  out.authority = decision.authority;
  out.why_zero = decision.why_zero;
  // Zero thrust is a decision, not a fault, unless navigation is missing while there is a set point.
  out.fault = decision.nav_missing && in.setpoint.has_value();
  // The loops start afresh when they get the thrusters back.
  if (decision.authority != Authority::kAutomatic) reset_loops();
  if (decision.authority == Authority::kTeleop) {
    const auto& lim = allocator_.axis_limits();
    const TeleopInput& t = *in.teleop;
    out.tau << t.surge * lim(0), t.sway * lim(1), t.heave * lim(2), 0, 0, t.yaw * lim(5);
  } else if (decision.authority == Authority::kAutomatic) {
    const SetpointInput& sp = *in.setpoint;
    const NavInput& nv = *in.nav;
    // An axis nobody controls gets no thrust, and its loop starts afresh when it is controlled again.
    if (!sp.depth_active) depth_.reset();
    if (!sp.heading_active) heading_.reset();
    if (!sp.surge_active) surge_.reset();
    if (sp.depth_active) out.tau(2) = depth_.update(sp.depth_m - nv.depth_m, nv.depth_rate_mps, dt_s);
    if (sp.heading_active) {
      const double e = wrap_180_deg(sp.heading_deg - nv.heading_deg);  // the short way round
      out.tau(5) = heading_.update(e, nv.yaw_rate_degps, dt_s);
    }
    if (sp.surge_active) {
      // The drag at the set speed, fed forward: the PI is left with accelerations and model error.
      const double u = sp.surge_mps;
      const double drag = params_.surge_feedforward
                              ? params_.surge_drag_linear * u + params_.surge_drag_quadratic * std::abs(u) * u
                              : 0.0;
      out.tau(0) = drag + surge_.update(u - nv.speed_mps, 0.0, dt_s);
    }
    if (sp.sway_active && allocator_.axis_limits()(1) > 0.0) out.tau(1) = sway_.update(sp.sway_mps, 0.0, dt_s);
  }
  out.omega_radps = out.why_zero.empty() ? allocator_.allocate(out.tau).omega_radps : stop();
  return out;
}

}  // namespace devre::lowlevel_core
