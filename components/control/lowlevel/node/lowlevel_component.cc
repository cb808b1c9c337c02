#include "lowlevel_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include "devre/runtime/scenario.h"

namespace devre {

void LowLevelComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  if (config.scenario == nullptr) throw std::logic_error("lowlevel needs its scenario");
  params_ = lowlevel_core::LowLevelParams::from_config(
      s, dynamics::load_vehicle(config.scenario->require_vehicle(config)));
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
}

void LowLevelComponent::activate(Context& ctx) {
  core_.emplace(params_);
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
  // Readers hand over validated samples only (validate.h: every number finite and in its range).
  for (auto& s : setpoint_in_.take()) {
    setpoint_ = s;
    setpoint_seen_ns_ = now;
  }
  for (auto& n : nav_in_.take()) {
    nav_ = n;
    nav_seen_ns_ = now;
  }
  for (auto& t : teleop_in_.take()) {
    teleop_ = t;
    teleop_seen_ns_ = now;
  }

  lowlevel_core::LowLevelInputs in;
  if (setpoint_) {
    const auto& s = *setpoint_;
    in.setpoint = lowlevel_core::SetpointInput{s.depth_active(), s.heading_active(), s.surge_active(),
                                               s.sway_active(),  s.depth_m(),        s.heading_deg(),
                                               s.surge_mps(),    s.sway_mps()};
    in.setpoint_age_ns = now - setpoint_seen_ns_;
  }
  if (nav_) {
    const auto& n = *nav_;
    in.nav = lowlevel_core::NavInput{n.depth_m(), n.depth_rate_mps(), n.heading_deg(), n.yaw_rate_degps(), n.speed_mps()};
    in.nav_age_ns = now - nav_seen_ns_;
  }
  if (teleop_) {
    const auto& t = *teleop_;
    in.teleop = lowlevel_core::TeleopInput{t.deadman(), t.surge(), t.sway(), t.heave(), t.yaw()};
    in.teleop_age_ns = now - teleop_seen_ns_;
  }
  const lowlevel_core::LowLevelOutput out = core_->step(in, dt);

  if (out.why_zero != why_zero_) {
    if (!out.why_zero.empty()) spdlog::warn("{}: zero thrust: {}", ctx.name(), out.why_zero);
    else spdlog::info("{}: controlling", ctx.name());
  }
  why_zero_ = out.why_zero;
  // The hand-over between the operator and the set points, with the silence that ended a teleop
  // (a stalled console or link shows here as the reason the propellers changed).
  if (out.authority != authority_) {
    if (out.authority == lowlevel_core::Authority::kTeleop) {
      spdlog::info("{}: teleop in command", ctx.name());
    } else if (authority_ == lowlevel_core::Authority::kTeleop && teleop_ && teleop_->deadman()) {
      spdlog::warn("{}: teleop silent for {:.2f} s (teleop_timeout_s {}): out of command", ctx.name(),
                   ns_to_s(now - teleop_seen_ns_), format_number(ns_to_s(core_->params().timeouts.teleop_ns)));
    }
  }
  authority_ = out.authority;
  ctx.health().set_fault(out.fault, out.why_zero);
  // The command is as virtual as the navigation and set point it follows.
  out_.set_source(derived_source({nav_ ? nav_->header().source() : common::SOURCE_REAL,
                                  setpoint_ ? setpoint_->header().source() : common::SOURCE_REAL}));
  command(out.omega_radps);
}

void LowLevelComponent::deactivate(Context& ctx) {
  (void)ctx;
  if (core_) command(core_->stop());  // stop before leaving
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::lowlevel() { return std::make_unique<LowLevelComponent>(); }

}  // namespace devre
