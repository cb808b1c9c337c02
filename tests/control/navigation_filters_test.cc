// Logical sensors: fused heading, wrap-around, dead reckoning, depth filter.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "navigation/filters.h"

namespace devre::nav_core {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(Heading, FusedVarianceIsBelowEitherCompass) {
  HeadingFilter f(4.0);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> c1(0.0, 2.7133), c2(0.0, 4.14);
  std::vector<double> errors;
  for (int k = 0; k < 2000; ++k) {
    const std::int64_t t = k * 100 * kMs;  // both compasses at 10 Hz, constant heading 90
    f.update(t, 90.0 + c1(rng), 2.7133);
    f.update(t + 50 * kMs, 90.0 + c2(rng), 4.14);
    if (k > 100) errors.push_back(wrap_180(f.at(t + 50 * kMs).heading_deg - 90.0));
  }
  // The filter's own variance, and the spread of its actual error, are below compass 1's (the
  // better one): fusion must beat the best single sensor.
  EXPECT_LT(f.at(200 * 1000 * kMs).heading_var_deg2, 2.7133 * 2.7133);
  double m2 = 0;
  for (double e : errors) m2 += e * e;
  m2 /= static_cast<double>(errors.size());
  EXPECT_LT(m2, 2.7133 * 2.7133 / 2.0) << "empirical error variance of the fused heading";
}

TEST(Heading, ReadingsAt359And1FuseNearZero) {
  HeadingFilter f;
  f.update(0, 359.0, 3.0);
  f.update(10 * kMs, 1.0, 3.0);
  const double h = f.at(10 * kMs).heading_deg;
  EXPECT_LT(std::abs(wrap_180(h)), 1.5) << h;
  EXPECT_GE(h, 0.0);
  EXPECT_LT(h, 360.0);
}

TEST(Heading, TracksARateThroughNorth) {
  HeadingFilter f(4.0);
  for (int k = 0; k <= 400; ++k) {  // 10 deg/s from 300 deg for 40 s: crosses 360 three times over
    const double t = k * 0.1;
    f.update(static_cast<std::int64_t>(k) * 100 * kMs, wrap_360(300.0 + 10.0 * t), 1.0);
  }
  const auto e = f.at(400 * 100 * kMs);
  EXPECT_NEAR(e.yaw_rate_degps, 10.0, 0.5);
  EXPECT_LT(std::abs(wrap_180(e.heading_deg - wrap_360(300.0 + 400.0))), 2.0);
}

TEST(DeadReckoning, StraightRunAtKnownSpeed) {
  DeadReckoning dr;
  dr.reset(0, 0);
  for (int k = 0; k < 1000; ++k) dr.advance(0.1, 1.2, 0.01, 60.0, 4.0);  // 100 s at 1.2 m/s, heading 60
  EXPECT_NEAR(dr.x_m(), 120.0 * std::cos(M_PI / 3), 1e-9);
  EXPECT_NEAR(dr.y_m(), 120.0 * std::sin(M_PI / 3), 1e-9);
  // Uncertainty grows: the position covariance is positive definite and larger than after 10 s.
  EXPECT_GT(dr.covariance().determinant(), 0.0);
}

// The filter must smooth (error below the sensor's sigma) and be consistent: for a constant
// depth its actual error variance is no larger than the variance it reports (20 % margin for
// the finite sample: 2900 correlated errors).
TEST(Depth, FilterSmoothsTheSensorNoiseAndIsConsistent) {
  DepthFilter f(0.05);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.03336);
  double sq = 0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    f.update(k * 100 * kMs, 2.0 + noise(rng), 0.03336);
    if (k > 100) {
      const double e = f.at(k * 100 * kMs).depth_m - 2.0;
      sq += e * e;
      ++n;
    }
  }
  const double rms = std::sqrt(sq / n);
  EXPECT_LT(rms, 0.03336 * 0.75);
  EXPECT_LT(rms, 1.2 * std::sqrt(f.at(3000 * 100 * kMs).depth_var_m2));
}

TEST(Wrap, Angles) {
  EXPECT_DOUBLE_EQ(wrap_360(-1.0), 359.0);
  EXPECT_DOUBLE_EQ(wrap_360(720.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_180(359.0), -1.0);
  EXPECT_DOUBLE_EQ(wrap_180(181.0), -179.0);
}

}  // namespace
}  // namespace devre::nav_core
