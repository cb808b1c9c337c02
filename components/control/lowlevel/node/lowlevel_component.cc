#include "lowlevel_component.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"

namespace devre {
namespace {

lowlevel_core::PidGains read_gains(const ConfigNode& section, const char* key, lowlevel_core::PidGains fallback) {
  auto node = section.find(key);
  if (!node) return fallback;
  node->allow_keys({"kp", "ki", "kd", "integral_band"});
  fallback.kp = node->number_or("kp", fallback.kp, Range::at_least(0.0));
  fallback.ki = node->number_or("ki", fallback.ki, Range::at_least(0.0));
  fallback.kd = node->number_or("kd", fallback.kd, Range::at_least(0.0));
  fallback.integral_band = node->number_or("integral_band", fallback.integral_band, Range::positive());
  return fallback;
}

bool finite_setpoint(const control::Setpoint& s) {
  return std::isfinite(s.depth_m()) && std::isfinite(s.heading_deg()) && std::isfinite(s.surge_mps()) &&
         std::isfinite(s.sway_mps());
}

}  // namespace

void LowLevelComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "depth", "heading", "surge", "sway", "mode", "teleop_timeout_s", "setpoint_timeout_s",
                "nav_timeout_s", "surge_feedforward"});
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  const std::string mode = s.choice_or("mode", "auto", {"auto", "teleop", "setpoints"});
  teleop_only_ = mode == "teleop";
  teleop_ignored_ = mode == "setpoints";
  depth_g_ = read_gains(s, "depth", {200.0, 1.0, 0.0});
  heading_g_ = read_gains(s, "heading", {3.0, 0.05, 2.5, 1e9, 10.0});
  surge_feedforward_ = s.boolean_or("surge_feedforward", true);
  surge_g_ = read_gains(s, "surge", {150.0, 20.0, 0.0, 1e9, 0.1});
  sway_g_ = read_gains(s, "sway", {150.0, 0.0, 0.0});  // open loop: no sway speed is measured
  teleop_timeout_ns_ = s_to_ns(s.number_or("teleop_timeout_s", 0.3, Range::positive()));
  setpoint_timeout_ns_ = s_to_ns(s.number_or("setpoint_timeout_s", 2.0, Range::positive()));
  nav_timeout_ns_ = s_to_ns(s.number_or("nav_timeout_s", 0.5, Range::positive()));
  if (config.scenario == nullptr) throw std::logic_error("lowlevel needs its scenario");
  const auto vehicle = dynamics::load_vehicle(config.scenario->require_vehicle(config.name));
  surge_drag_linear_ = vehicle.damping_linear(0);
  surge_drag_quadratic_ = vehicle.damping_quadratic(0);
  thrusters_.clear();
  for (const auto& t : vehicle.thrusters) {
    thrusters_.push_back({t.name, t.position_G_m, t.direction_G, t.gain_n_per_radps2, t.max_omega_radps});
  }
}

void LowLevelComponent::activate(Context& ctx) {
  allocator_.emplace(thrusters_);
  const auto& lim = allocator_->axis_limits();
  // Each loop may ask for what the thrusters can give along its axis, no more.
  depth_g_.output_limit = lim(2);
  heading_g_.output_limit = lim(5);
  surge_g_.output_limit = lim(0);
  sway_g_.output_limit = lim(1);
  depth_pid_ = lowlevel_core::Pid(depth_g_);
  heading_pid_ = lowlevel_core::Pid(heading_g_);
  surge_pid_ = lowlevel_core::Pid(surge_g_);
  sway_pid_ = lowlevel_core::Pid(sway_g_);
  setpoint_in_ = ctx.bus().reader(topics::kSetpoint, 32);
  nav_in_ = ctx.bus().reader(topics::kNavState, 32);
  teleop_in_ = ctx.bus().reader(topics::kTeleop, 32);
  out_ = ctx.bus().writer(topics::kThrusterCommand, ctx.identity());
  last_ns_ = ctx.now_ns();
}

void LowLevelComponent::command(const Eigen::VectorXd& omega) {
  actuators::ThrusterCommand cmd;
  for (Eigen::Index i = 0; i < omega.size(); ++i) cmd.omega_radps().push_back(omega(i));
  out_.write(cmd);
}

void LowLevelComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  const double dt = ns_to_s(now - last_ns_);
  last_ns_ = now;
  for (auto& s : setpoint_in_.take()) {
    if (!finite_setpoint(s)) {
      ctx.reject(std::string(topics::kSetpoint.info.name), "depth_m/heading_deg/surge_mps/sway_mps", "not finite");
      continue;
    }
    setpoint_ = s;
    setpoint_seen_ns_ = now;
  }
  for (auto& n : nav_in_.take()) {
    if (!std::isfinite(n.depth_m()) || !std::isfinite(n.heading_deg()) || !std::isfinite(n.speed_mps())) {
      ctx.reject(std::string(topics::kNavState.info.name), "depth_m/heading_deg/speed_mps", "not finite");
      continue;
    }
    nav_ = n;
    nav_seen_ns_ = now;
  }
  for (auto& t : teleop_in_.take()) {
    const bool ok = std::isfinite(t.surge()) && std::isfinite(t.sway()) && std::isfinite(t.heave()) &&
                    std::isfinite(t.yaw()) && std::abs(t.surge()) <= 1 && std::abs(t.sway()) <= 1 &&
                    std::abs(t.heave()) <= 1 && std::abs(t.yaw()) <= 1;
    if (!ok) {
      ctx.reject(std::string(topics::kTeleop.info.name), "surge/sway/heave/yaw", "not finite or outside [-1, 1]");
      continue;
    }
    teleop_ = t;
    teleop_seen_ns_ = now;
  }

  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
  lowlevel_core::ArbiterInputs in;
  in.teleop_only = teleop_only_;
  if (teleop_ && !teleop_ignored_) {
    in.teleop_age_ns = now - teleop_seen_ns_;
    in.deadman = teleop_->deadman();
  }
  if (nav_) in.nav_age_ns = now - nav_seen_ns_;
  if (setpoint_) in.setpoint_age_ns = now - setpoint_seen_ns_;
  const auto decision = lowlevel_core::arbitrate(in, {teleop_timeout_ns_, nav_timeout_ns_, setpoint_timeout_ns_});
  const std::string& why_zero = decision.why_zero;
  if (decision.authority != lowlevel_core::Authority::kAutomatic) {
    // The loops start afresh when they get the thrusters back.
    depth_pid_.reset();
    heading_pid_.reset();
    surge_pid_.reset();
    sway_pid_.reset();
  }
  if (decision.authority == lowlevel_core::Authority::kTeleop) {
    const auto& lim = allocator_->axis_limits();
    tau << teleop_->surge() * lim(0), teleop_->sway() * lim(1), teleop_->heave() * lim(2), 0, 0,
        teleop_->yaw() * lim(5);
  } else if (decision.authority == lowlevel_core::Authority::kAutomatic) {
    const auto& sp = *setpoint_;
    const auto& nv = *nav_;
    // An axis nobody controls gets no thrust, and its loop starts afresh when it is controlled again.
    if (!sp.depth_active()) depth_pid_.reset();
    if (!sp.heading_active()) heading_pid_.reset();
    if (!sp.surge_active()) surge_pid_.reset();
    if (sp.depth_active()) tau(2) = depth_pid_.update(sp.depth_m() - nv.depth_m(), nv.depth_rate_mps(), dt);
    if (sp.heading_active()) {
      const double e = std::remainder(sp.heading_deg() - nv.heading_deg(), 360.0);  // shortest way round
      tau(5) = heading_pid_.update(e, nv.yaw_rate_degps(), dt);
    }
    if (sp.surge_active()) {
      // The drag at the set speed, fed forward: the PI is left with accelerations and model error.
      const double u = sp.surge_mps();
      const double drag = surge_feedforward_ ? surge_drag_linear_ * u + surge_drag_quadratic_ * std::abs(u) * u : 0.0;
      tau(0) = drag + surge_pid_.update(u - nv.speed_mps(), 0.0, dt);
    }
    if (sp.sway_active() && allocator_->axis_limits()(1) > 0.0) tau(1) = sway_pid_.update(sp.sway_mps(), 0.0, dt);
  }
  const bool zero = !why_zero.empty();
  if (zero != !why_zero_.empty() || (zero && why_zero != why_zero_)) {
    if (zero) spdlog::warn("{}: zero thrust: {}", ctx.name(), why_zero);
    else spdlog::info("{}: controlling", ctx.name());
  }
  why_zero_ = why_zero;
  // Zero thrust is a decision, not a fault, unless navigation is missing.
  ctx.health().set_fault(why_zero == "no fresh nav/state" && setpoint_.has_value(), why_zero);
  // The command is as virtual as the navigation and set point it follows.
  out_.set_source(derived_source({nav_ ? nav_->header().source() : common::SOURCE_REAL,
                                  setpoint_ ? setpoint_->header().source() : common::SOURCE_REAL}));
  command(zero ? Eigen::VectorXd::Zero(static_cast<Eigen::Index>(thrusters_.size()))
               : allocator_->allocate(tau).omega_radps);
}

void LowLevelComponent::deactivate(Context& ctx) {
  (void)ctx;
  command(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(thrusters_.size())));  // stop before leaving
}

void LowLevelComponent::shutdown() {
  setpoint_in_.reset();
  nav_in_.reset();
  teleop_in_.reset();
  out_.reset();
}

}  // namespace devre
