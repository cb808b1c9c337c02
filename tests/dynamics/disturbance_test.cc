// The sea's disturbance (dynamics/disturbance.h): a first-order Gauss-Markov process per axis,
// checked against its analytic statistics with tolerances from the sample size, and its force in
// the model's step.

#include "dynamics/disturbance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "dynamics/vehicle_model.h"
#include "dynamics/vehicle_params.h"
#include "garbi.h"

namespace devre::dynamics {
namespace {

struct Series {
  std::vector<double> x;
  double mean() const {
    double m = 0;
    for (double v : x) m += v;
    return m / static_cast<double>(x.size());
  }
  double sd() const {
    const double m = mean();
    double s2 = 0;
    for (double v : x) s2 += (v - m) * (v - m);
    return std::sqrt(s2 / static_cast<double>(x.size() - 1));
  }
  double autocorrelation(std::size_t lag) const {
    const double m = mean();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      den += (x[i] - m) * (x[i] - m);
      if (i + lag < x.size()) num += (x[i] - m) * (x[i + lag] - m);
    }
    return num / den;
  }
};

Series run(double sigma, double time_constant_s, double dt_s, double duration_s, int axis, std::uint64_t seed) {
  DisturbanceParams p;
  p.sigma(axis) = sigma;
  p.time_constant_s = time_constant_s;
  Disturbance d(p, seed);
  Series s;
  const auto n = static_cast<std::size_t>(duration_s / dt_s);
  s.x.reserve(n);
  for (std::size_t i = 0; i < n; ++i) s.x.push_back(d.advance(dt_s)(axis));
  return s;
}

// For an AR(1) sample of N steps with a = exp(-dt/T) over Tobs = N dt >> T (Bartlett):
//   sd(mean) = sigma sqrt(2 T / Tobs), sd(s) / sigma = sqrt(T / Tobs),
//   var(r_k) = [(1 + a^2)(1 - a^2k) / (1 - a^2) - 2k a^2k] / N.
// Each check is at 4 of its standard deviations: a false failure about once in 16,000 runs.
void expect_statistics(const Series& s, double sigma, double time_constant_s, double dt_s) {
  const double n = static_cast<double>(s.x.size());
  const double t_obs = n * dt_s;
  EXPECT_NEAR(s.mean(), 0.0, 4.0 * sigma * std::sqrt(2.0 * time_constant_s / t_obs));
  EXPECT_NEAR(s.sd(), sigma, 4.0 * sigma * std::sqrt(time_constant_s / t_obs));
  const auto k = static_cast<std::size_t>(std::lround(time_constant_s / dt_s));
  const double a = std::exp(-dt_s / time_constant_s), a2k = std::pow(a, 2.0 * static_cast<double>(k));
  const double var_r = ((1 + a * a) * (1 - a2k) / (1 - a * a) - 2.0 * static_cast<double>(k) * a2k) / n;
  EXPECT_NEAR(s.autocorrelation(k), std::exp(-1.0), 4.0 * std::sqrt(var_r)) << "at a lag of one time constant";
}

TEST(Disturbance, IsStationaryWithItsStandardDeviationAndTimeConstant) {
  expect_statistics(run(2.0, 1.0, 0.01, 2000.0, 5, 7), 2.0, 1.0, 0.01);
}

TEST(Disturbance, ItsStatisticsDoNotDependOnTheStep) {
  expect_statistics(run(3.0, 2.0, 0.1, 8000.0, 1, 8), 3.0, 2.0, 0.1);
  expect_statistics(run(3.0, 2.0, 0.005, 4000.0, 1, 9), 3.0, 2.0, 0.005);
}

TEST(Disturbance, IsStationaryFromTheFirstStep) {
  // The first value of many independent processes has the stationary spread (no warm-up).
  std::vector<double> first;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) first.push_back(run(1.5, 10.0, 0.01, 0.01, 2, seed).x[0]);
  Series s{first};
  EXPECT_NEAR(s.sd(), 1.5, 4.0 * 1.5 / std::sqrt(2.0 * 4000.0));
  EXPECT_NEAR(s.mean(), 0.0, 4.0 * 1.5 / std::sqrt(4000.0));
}

TEST(Disturbance, IsDeterministicForASeedAndOnlyOnItsAxes) {
  DisturbanceParams p;
  p.sigma << 1, 2, 0, 0, 0, 3;
  Disturbance a(p, 42), b(p, 42), c(p, 43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto fa = a.advance(0.01);
    EXPECT_EQ(fa, b.advance(0.01));
    differs = differs || fa != c.advance(0.01);
    EXPECT_EQ(fa(2), 0.0);
    EXPECT_EQ(fa(3), 0.0);
    EXPECT_EQ(fa(4), 0.0);
  }
  EXPECT_TRUE(differs) << "another seed, another sea";
}

TEST(Disturbance, BadParametersAreRefused) {
  DisturbanceParams p;
  p.sigma(5) = 1.0;
  p.time_constant_s = 0.0;
  EXPECT_THROW(Disturbance(p, 1), std::invalid_argument);
  p.time_constant_s = 5.0;
  p.sigma(0) = -1.0;
  EXPECT_THROW(Disturbance(p, 1), std::invalid_argument);
  p.sigma(0) = std::nan("");
  EXPECT_THROW(Disturbance(p, 1), std::invalid_argument);
}

TEST(Disturbance, TheStepAddsItToTheThrustAndReportsTheThrustAlone) {
  const VehicleModel model(garbi());
  Vector6d env;
  env << 3.0, -2.0, 1.0, 0.5, -0.4, 2.0;
  ThrusterVector cmd = ThrusterVector::Zero();
  cmd(0) = cmd(1) = 100.0;
  DynamicsState with = model.make_state(Vector6d::Zero()), without = with;
  ASSERT_EQ(model.step(with, cmd, 0.01, env), StepStatus::kOk);
  ASSERT_EQ(model.step(without, cmd, 0.01), StepStatus::kOk);
  EXPECT_EQ(with.tau, without.tau) << "state.tau is the thrust";
  // The acceleration at the new state is eq. 2 for thrust plus disturbance.
  const Vector6d expected = model.acceleration_from_tau(with.eta, with.nu, with.tau + env);
  EXPECT_LT((with.nu_dot - expected).norm(), 1e-12);
  EXPECT_GT((with.nu - without.nu).norm(), 1e-6);
}

TEST(Disturbance, AConstantYawMomentAtRestTurnsAtTheDampingBalance) {
  // At rest, N = (N_r + N_rr |r|) r (no lift, no Munk moment without sway): the terminal rate.
  // Trimmed (buoyancy = weight) and deep, as in vehicle_model_test; 200 s is hundreds of the yaw
  // time constant (0.4 s near the terminal rate).
  VehicleParams p = garbi();
  p.buoyancy_n = p.weight_n();
  const VehicleModel model(p);
  Vector6d env = Vector6d::Zero();
  env(5) = 4.0;
  Vector6d deep = Vector6d::Zero();
  deep(2) = 100.0;
  DynamicsState s = model.make_state(deep);
  for (int i = 0; i < 20000; ++i) ASSERT_EQ(model.step(s, ThrusterVector::Zero(), 0.01, env), StepStatus::kOk);
  const double nr = p.damping_linear(5), nrr = p.damping_quadratic(5);
  const double r = (-nr + std::sqrt(nr * nr + 4.0 * nrr * env(5))) / (2.0 * nrr);
  EXPECT_NEAR(s.nu(5), r, 1e-6 * r);
}

TEST(Disturbance, ANonFiniteForceIsNeverIntegrated) {
  const VehicleModel model(garbi());
  DynamicsState s = model.make_state(Vector6d::Zero());
  const DynamicsState before = s;
  Vector6d env = Vector6d::Zero();
  env(5) = std::nan("");
  EXPECT_EQ(model.step(s, ThrusterVector::Zero(), 0.01, env), StepStatus::kNonFiniteCommand);
  EXPECT_EQ(s.nu, before.nu);
  EXPECT_EQ(s.step, before.step);
}

}  // namespace
}  // namespace devre::dynamics
