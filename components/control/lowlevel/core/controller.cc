#include "lowlevel/controller.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace devre::lowlevel_core {

double Pid::update(double error, double measurement_rate, double dt) {
  const double p = g_.kp * error;
  const double d = -g_.kd * measurement_rate;
  const double unsaturated = p + g_.ki * integral_ + d;
  const bool pushing_further = (unsaturated >= g_.output_limit && error > 0.0) ||
                               (unsaturated <= -g_.output_limit && error < 0.0);
  if (dt > 0.0 && !pushing_further && std::abs(error) < g_.integral_band) integral_ += error * dt;
  if (g_.ki > 0.0) {
    const double max_integral = g_.output_limit / g_.ki;
    integral_ = std::clamp(integral_, -max_integral, max_integral);
  }
  return std::clamp(p + g_.ki * integral_ + d, -g_.output_limit, g_.output_limit);
}

Allocator::Allocator(std::vector<Thruster> thrusters) : thrusters_(std::move(thrusters)) {
  const auto n = static_cast<Eigen::Index>(thrusters_.size());
  b_.resize(6, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& t = thrusters_[static_cast<std::size_t>(i)];
    b_.col(i).head<3>() = t.direction_G;
    b_.col(i).tail<3>() = t.position_G_m.cross(t.direction_G);
    Eigen::Index axis = 0;
    t.direction_G.cwiseAbs().maxCoeff(&axis);
    group_.push_back(static_cast<int>(axis));
  }
  b_pinv_ = b_.completeOrthogonalDecomposition().pseudoInverse();
  for (int k = 0; k < 6; ++k) {
    double limit = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& t = thrusters_[static_cast<std::size_t>(i)];
      limit += std::abs(b_(k, i)) * t.gain_n_per_radps2 * t.max_omega_radps * t.max_omega_radps;
    }
    axis_limits_(k) = limit;
  }
}

Allocator::Result Allocator::allocate(const Eigen::Matrix<double, 6, 1>& tau) const {
  Result r;
  r.thrust_n = b_pinv_ * tau;
  const auto n = static_cast<Eigen::Index>(thrusters_.size());
  for (int axis = 0; axis < 3; ++axis) {
    double scale = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (group_[static_cast<std::size_t>(i)] != axis) continue;
      const auto& t = thrusters_[static_cast<std::size_t>(i)];
      const double f_max = t.gain_n_per_radps2 * t.max_omega_radps * t.max_omega_radps;
      scale = std::max(scale, std::abs(r.thrust_n(i)) / f_max);
    }
    if (scale > 1.0) {
      r.saturated = true;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (group_[static_cast<std::size_t>(i)] == axis) r.thrust_n(i) /= scale;
      }
    }
  }
  r.omega_radps.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double f = r.thrust_n(i);
    const double gain = thrusters_[static_cast<std::size_t>(i)].gain_n_per_radps2;
    r.omega_radps(i) = std::copysign(std::sqrt(std::abs(f) / gain), f);  // u = omega |omega|
  }
  return r;
}

Eigen::Matrix<double, 6, 1> Allocator::force_of(const Eigen::VectorXd& omega) const {
  Eigen::VectorXd f(omega.size());
  for (Eigen::Index i = 0; i < omega.size(); ++i) {
    f(i) = thrusters_[static_cast<std::size_t>(i)].gain_n_per_radps2 * omega(i) * std::abs(omega(i));
  }
  return b_ * f;
}

Arbitration arbitrate(const ArbiterInputs& in, const ArbiterTimeouts& timeouts) {
  const bool teleop_fresh = in.teleop_age_ns && *in.teleop_age_ns <= timeouts.teleop_ns;
  if (teleop_fresh || in.teleop_only) {
    if (!teleop_fresh) return {Authority::kZero, "teleop: no fresh teleop sample (deadman)"};
    if (!in.deadman) return {Authority::kZero, "teleop: deadman released"};
    return {Authority::kTeleop, ""};
  }
  if (!in.nav_age_ns || *in.nav_age_ns > timeouts.nav_ns) return {Authority::kZero, "no fresh nav/state", true};
  if (!in.setpoint_age_ns || *in.setpoint_age_ns > timeouts.setpoint_ns) {
    return {Authority::kZero, "no fresh control/setpoint"};
  }
  return {Authority::kAutomatic, ""};
}

}  // namespace devre::lowlevel_core
