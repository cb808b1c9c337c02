#pragma once
// lowlevel: the low-level controller (paper sections 5.2 and 6).
//
//   reads   control/setpoint, nav/state, hmi/teleop
//   writes  actuators/thrusters (safety profile: if it stops, the thrusters stop)
//   params  rate_hz              loop and command rate [Hz], default 20
//           depth:   {kp, ki, kd, integral_band}  heave force per metre of depth error;
//                                  paper: kp 200, ki 1, kd 0
//           heading: {kp, ki, kd, integral_band}  yaw moment per degree of heading error;
//                                  default 3, 0.05, 2.5, band 10 deg (docs/CONTROL.md)
//           surge:   {kp, ki, kd}  surge force per m/s of speed error, on top of the feed-forward
//                                  of the hull's drag at the set speed (X_u u + X_uu |u| u from
//                                  the vehicle file); default 150, 20, 0, band 0.1 m/s
//           surge_feedforward    default true
//           sway:    {kp, ki, kd}  sway force per m/s (only with a lateral thruster)
//           mode                 auto (set points; a fresh teleop with deadman overrides),
//                                teleop (set points ignored) or setpoints (teleop ignored: the
//                                reactive layer's teleop behaviour turns the joystick into set
//                                points, assisted teleoperation)
//           teleop_timeout_s     teleop older than this is no teleop [s], default 0.3
//           setpoint_timeout_s   set point older than this is none [s], default 2
//           nav_timeout_s        navigation older than this: zero thrust and FAULT [s], 0.5
// Thrusters come from the scenario's vehicle file (dynamics `thrusters:` list). The control law is
// the core's (lowlevel/low_level.h): this node reads the topics, calls it and writes the command.
//
// Teleop: while teleop samples keep coming (younger than teleop_timeout_s) they command the
// thrust, each axis demand in [-1, 1] of that axis' full force; with the deadman released, or
// when they stop coming in teleop mode, the command is zero thrust.

#include <optional>

#include "devre/runtime/node.h"
#include "lowlevel/low_level.h"

namespace devre {

class LowLevelComponent final : public Component {
  DEVRE_NODE_HOOKS;
  // The navigation's estimate: a data-triggered low level commands anew on each.
  std::vector<std::string> driving_inputs() const override { return {std::string(topics::kNavState.info.name)}; }
  void deactivate(Context& ctx) override;

 private:
  void command(const Eigen::VectorXd& omega);

  lowlevel_core::LowLevelParams params_;
  std::optional<lowlevel_core::LowLevel> core_;  // made afresh at every activation
  std::optional<control::Setpoint> setpoint_;
  std::int64_t setpoint_seen_ns_ = 0;
  std::optional<control::Teleop> teleop_;
  std::int64_t teleop_seen_ns_ = 0;
  std::optional<nav::NavState> nav_;
  std::int64_t nav_seen_ns_ = 0;
  std::int64_t last_ns_ = 0;
  std::string why_zero_;
  lowlevel_core::Authority authority_ = lowlevel_core::Authority::kZero;

  Reader<control::Setpoint> setpoint_in_;
  Reader<nav::NavState> nav_in_;
  Reader<control::Teleop> teleop_in_;
  Writer<actuators::ThrusterCommand> out_;
};

}  // namespace devre
