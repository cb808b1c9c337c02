#pragma once
// Disturbance: the slowly varying environmental force of the sea on the vehicle (wave drift,
// turbulence, the unsteady part of a current), in the form Fossen uses for it in observer design
// (Fossen 2011, "Handbook of Marine Craft Hydrodynamics and Motion Control", section 11.3.1,
// the bias model): each axis of the generalised force in {G} a first-order Gauss-Markov process
//
//   b_dot = -b / T + w,   w white,
//
// stationary with standard deviation sigma and autocorrelation exp(-|lag| / T). Discretised
// exactly over a step dt: b <- a b + sigma sqrt(1 - a^2) n, a = exp(-dt / T), n ~ N(0, 1), so the
// statistics do not depend on the step; the process starts from a draw of its stationary
// distribution. Deterministic for a seed (std::mt19937_64; the normal deviates are libstdc++'s).
//
// Reads:  nothing (a seed). Writes: the force in N (surge, sway, heave) and N m (roll, pitch, yaw),
// held over each model step. An axis with sigma 0 stays 0.

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace devre::dynamics {

struct DisturbanceParams {
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();  // N, N, N, N m, N m, N m
  double time_constant_s = 10.0;
  bool any() const { return (sigma.array() > 0.0).any(); }
};

class Disturbance {
 public:
  Disturbance(const DisturbanceParams& params, std::uint64_t seed);
  // Advances the process by dt_s (> 0) and returns the force for the step that follows.
  const Eigen::Matrix<double, 6, 1>& advance(double dt_s);

 private:
  DisturbanceParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Matrix<double, 6, 1> b_ = Eigen::Matrix<double, 6, 1>::Zero();
  double dt_s_ = -1.0, a_ = 0.0, b_gain_ = 0.0;  // the discretisation of the last dt
};

}  // namespace devre::dynamics
