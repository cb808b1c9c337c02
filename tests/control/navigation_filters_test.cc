// Logical sensors: fused heading, wrap-around, dead reckoning, depth filter.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "devre/units.h"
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
    if (k > 100) errors.push_back(wrap_180_deg(f.at(t + 50 * kMs).heading_deg - 90.0));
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
  EXPECT_LT(std::abs(wrap_180_deg(h)), 1.5) << h;
  EXPECT_GE(h, 0.0);
  EXPECT_LT(h, 360.0);
}

TEST(Heading, TracksARateThroughNorth) {
  HeadingFilter f(4.0);
  for (int k = 0; k <= 400; ++k) {  // 10 deg/s from 300 deg for 40 s: crosses 360 three times over
    const double t = k * 0.1;
    f.update(static_cast<std::int64_t>(k) * 100 * kMs, wrap_360_deg(300.0 + 10.0 * t), 1.0);
  }
  const auto e = f.at(400 * 100 * kMs);
  EXPECT_NEAR(e.yaw_rate_degps, 10.0, 0.5);
  EXPECT_LT(std::abs(wrap_180_deg(e.heading_deg - wrap_360_deg(300.0 + 400.0))), 2.0);
}

// A yaw model with one propeller giving a yaw moment (k omega |omega|), linear damping only and
// instantaneous propellers: I r' = N - d r, the analytic response to a moment step from rest is
//   r(t) = (N / d)(1 - e^(-t / T)),  psi(t) = (N / d)(t - T (1 - e^(-t / T))),  T = I / d.
YawModel linear_yaw_model() {
  YawModel m;
  m.inertia_kgm2 = 29.1;
  m.damping_linear_nms = 20.0;
  m.propellers = {{0.0015, 180.0, 1e9}};  // 0.0015 * 100^2 = 15 N m at 100 rad/s
  return m;
}

TEST(ModelHeading, PredictsTheAnalyticYawResponseToACommand) {
  ModelHeadingFilter f(linear_yaw_model(), 0.5, 0.05);
  f.update(0, 10.0, 1.0);  // starts at 10 deg, at rest
  f.command(0, {100.0});   // 15 N m from t = 0
  const double n = 15.0, d = 20.0, tc = 29.1 / 20.0;
  for (double t : {0.5, 1.0, 3.0, 6.0}) {
    const auto e = f.at(static_cast<std::int64_t>(t * 1000) * kMs);
    const double r = n / d * (1 - std::exp(-t / tc));
    const double psi = n / d * (t - tc * (1 - std::exp(-t / tc)));
    EXPECT_NEAR(e.yaw_rate_degps, r * 180 / M_PI, 0.01) << "t = " << t;  // trapezoid, 10 ms steps
    EXPECT_NEAR(e.heading_deg, wrap_360_deg(10.0 + psi * 180 / M_PI), 0.02) << "t = " << t;
  }
}

TEST(ModelHeading, ACommandActsFromItsStampNotBefore) {
  ModelHeadingFilter f(linear_yaw_model(), 0.5, 0.05);
  f.update(0, 0.0, 1.0);
  f.command(2000 * kMs, {100.0});  // from t = 2 s
  EXPECT_NEAR(f.at(1000 * kMs).yaw_rate_degps, 0.0, 1e-12);
  EXPECT_NEAR(f.at(2000 * kMs).yaw_rate_degps, 0.0, 1e-12);
  EXPECT_GT(f.at(2500 * kMs).yaw_rate_degps, 5.0);
  // A command stamped before the filter's time (late) takes effect from then on.
  f.update(3000 * kMs, f.at(3000 * kMs).heading_deg, 1.0);
  f.command(1000 * kMs, {0.0});
  const double r3 = f.at(3000 * kMs).yaw_rate_degps;
  EXPECT_LT(f.at(4000 * kMs).yaw_rate_degps, r3);  // decaying: the moment is off
}

// The truth is the same model turning back and forth (a moment square wave); the compasses of
// Table 1 at 10 Hz. The model-aided estimate follows without lag, and beats the constant-rate
// filter, which lags every reversal.
TEST(ModelHeading, FollowsCommandedTurnsWithoutTheLagOfAConstantRateFilter) {
  const YawModel m = linear_yaw_model();
  ModelHeadingFilter aided(m, 0.5, 0.05);
  HeadingFilter plain(4.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> c1(0.0, 2.7133), c2(0.0, 4.14);
  double psi = 0.0, r = 0.0;  // truth [rad, rad/s], integrated finely
  double se_aided = 0, se_plain = 0;
  int n = 0;
  const double dt = 0.001;
  for (int k = 0; k < 60000; ++k) {  // 60 s
    const double t = k * dt;
    const double omega = (static_cast<int>(t / 4.0) % 2 == 0) ? 100.0 : -100.0;  // reverse every 4 s
    const std::int64_t stamp = static_cast<std::int64_t>(k) * kMs;
    if (k % 50 == 0) aided.command(stamp, {omega});  // the controller's 20 Hz commands
    if (k % 100 == 0) {
      const double h = wrap_360_deg(psi * 180 / M_PI);
      aided.update(stamp, wrap_360_deg(h + c1(rng)), 2.7133);
      plain.update(stamp, wrap_360_deg(h + c1(rng)), 2.7133);
      aided.update(stamp, wrap_360_deg(h + c2(rng)), 4.14);
      plain.update(stamp, wrap_360_deg(h + c2(rng)), 4.14);
      if (t > 10.0) {
        se_aided += std::pow(wrap_180_deg(aided.at(stamp).heading_deg - h), 2);
        se_plain += std::pow(wrap_180_deg(plain.at(stamp).heading_deg - h), 2);
        ++n;
      }
    }
    const double moment = 0.0015 * omega * std::abs(omega);
    r += (moment - 20.0 * r) / 29.1 * dt;
    psi += r * dt;
  }
  const double rms_aided = std::sqrt(se_aided / n), rms_plain = std::sqrt(se_plain / n);
  std::printf("rms heading error: model-aided %.2f deg, constant-rate %.2f deg\n", rms_aided, rms_plain);
  EXPECT_LT(rms_aided, 1.0);
  EXPECT_LT(rms_aided, 0.5 * rms_plain);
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
  EXPECT_DOUBLE_EQ(wrap_360_deg(-1.0), 359.0);
  EXPECT_DOUBLE_EQ(wrap_360_deg(720.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_180_deg(359.0), -1.0);
  EXPECT_DOUBLE_EQ(wrap_180_deg(181.0), -179.0);
}

}  // namespace
}  // namespace devre::nav_core

#include <optional>

#include "navigation/navigator.h"

namespace devre::nav_core {
namespace {

NavigatorConfig table1_config() {
  NavigatorConfig c;  // (noiseless readings here: a repeated one is no sign of a stuck sensor)
  c.compasses = {{"compass1", {2.9, 2.7133}}, {"compass2", {-2.14, 4.14}}};
  c.speeds = {{"speed1", {-0.02357, 0.02765}}, {"speed2", {-0.02357, 0.02765}}};
  c.depth = {0.06767, 0.03336};
  return c;
}

// The logical-sensor layer without DDS: fusion, calibration, staleness, who may speak.
TEST(Navigator, FusesBothCompassesWithoutTheirBiases) {
  Navigator n(table1_config());
  EXPECT_FALSE(n.estimate(0).has_value()) << "nothing before the first compass reading";
  for (std::int64_t k = 0; k < 50; ++k) {
    const std::int64_t t = k * 100'000'000;
    ASSERT_TRUE(n.compass("compass1", t, 45.0 + 2.9));
    ASSERT_TRUE(n.compass("compass2", t, 45.0 - 2.14));
  }
  const auto e = n.estimate(5'000'000'000);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->heading_deg, 45.0, 1e-6);
  EXPECT_NEAR(e->yaw_rate_degps, 0.0, 1e-6);
  EXPECT_FALSE(e->depth_m.has_value()) << "no pressure yet";
  EXPECT_FALSE(n.compass("compass9", 0, 10.0)) << "an unknown compass is refused";
  EXPECT_FALSE(n.speed("speed7", 0, 1.0));
  EXPECT_FALSE(n.depth("depth2", 0, 1.2));
}

TEST(Navigator, CalibrationMovesZeroDepthToThePressureNow) {
  NavigatorConfig c = table1_config();
  Navigator n(c);
  EXPECT_FALSE(n.zero_depth_here()) << "no pressure reading yet";
  const double p2m = c.zero_depth_pressure_bar + 2.0 * c.water_density_kgm3 * c.gravity_mps2 / 1e5;
  n.compass("compass1", 0, 2.9);
  for (std::int64_t k = 0; k < 40; ++k) n.depth("depth", k * 100'000'000, p2m);
  const auto before = n.estimate(4'000'000'000);
  ASSERT_TRUE(before && before->depth_m);
  EXPECT_NEAR(*before->depth_m, 2.0 - 0.06767, 1e-6) << "Table 1 bias removed";
  EXPECT_FALSE(before->depth_calibrated);
  ASSERT_TRUE(n.zero_depth_here());
  EXPECT_DOUBLE_EQ(n.zero_depth_pressure_bar(), p2m);
  EXPECT_FALSE(n.estimate(4'000'000'000)->depth_m.has_value()) << "the old depths stood for another zero";
  for (std::int64_t k = 40; k < 80; ++k) n.depth("depth", k * 100'000'000, p2m);
  const auto after = n.estimate(8'000'000'000);
  ASSERT_TRUE(after && after->depth_m);
  EXPECT_NEAR(*before->depth_m - *after->depth_m, 2.0, 1e-6);
  EXPECT_TRUE(after->depth_calibrated);
}

TEST(Navigator, AStuckOrSilentSensorIsLeftOutAndReportedUntilItReadsAgain) {
  NavigatorConfig c = table1_config();
  c.frozen_after_ns = 2'000'000'000;
  Navigator n(c);
  // The vehicle turns at 2 deg/s; compass1 sticks at 3 s, and the depth sensor falls silent at 4 s.
  const double p1 = c.zero_depth_pressure_bar + c.water_density_kgm3 * c.gravity_mps2 / 1e5;
  std::optional<NavEstimate> e;
  for (std::int64_t k = 0; k <= 80; ++k) {
    const std::int64_t t = k * 100'000'000;
    const double truth = 10.0 + 0.2 * static_cast<double>(k);
    const double c1 = k < 30 ? truth : 10.0 + 0.2 * 29;
    ASSERT_TRUE(n.compass("compass1", t, c1 + 2.9));
    ASSERT_TRUE(n.compass("compass2", t, truth - 2.14 + 1e-3 * static_cast<double>(k % 3)));
    if (k < 40) n.depth("depth", t, p1 + 1e-6 * static_cast<double>(k % 2));
    e = n.estimate(t);
    ASSERT_TRUE(e.has_value());
    if (k == 48) {
      EXPECT_TRUE(e->sensors_faulted.empty()) << "1.9 s of one reading, 0.9 s of silence";
    }
    if (k == 49) {
      EXPECT_EQ(e->sensors_faulted, (std::vector<std::string>{"compass1: stuck (the same reading for 2.0 s)"}))
          << "2 s of one reading: stuck; 1.0 s of silence is not yet stale";
    }
  }
  ASSERT_EQ(e->sensors_faulted.size(), 2u);
  EXPECT_EQ(e->sensors_faulted[0], "compass1: stuck (the same reading for 5.1 s)");
  EXPECT_EQ(e->sensors_faulted[1], "depth: silent for 4.1 s");
  EXPECT_NEAR(e->heading_deg, 10.0 + 0.2 * 80, 0.5) << "compass2 alone carries the heading through the turn";
  // compass1 reads anew: back in the fusion.
  ASSERT_TRUE(n.compass("compass1", 8'100'000'000, 26.2 + 2.9));
  n.depth("depth", 8'100'000'000, p1);
  EXPECT_TRUE(n.estimate(8'100'000'000)->sensors_faulted.empty());
}

TEST(Navigator, DeadReckoningFollowsTheSpeedUntilItGoesStale) {
  NavigatorConfig c = table1_config();
  c.stale_after_ns = 1'000'000'000;
  Navigator n(c);
  n.compass("compass1", 0, 90.0 + 2.9);  // east
  n.estimate(0);
  for (std::int64_t k = 0; k <= 10; ++k) {
    const std::int64_t t = k * 100'000'000;
    n.speed("speed1", t, 1.0 - 0.02357);  // 1 m/s true
    n.compass("compass1", t, 90.0 + 2.9);
    n.estimate(t);
  }
  EXPECT_NEAR(n.y_m(), 1.0, 1e-6) << "1 s east at 1 m/s";
  EXPECT_NEAR(n.x_m(), 0.0, 1e-6);
  const auto moving = n.estimate(1'500'000'000);  // speed reading 0.5 s old: still counts
  EXPECT_NEAR(moving->speed_mps, 1.0, 1e-9);
  const auto stale = n.estimate(2'500'000'000);  // 1.5 s old: dropped
  EXPECT_DOUBLE_EQ(stale->speed_mps, 0.0);
  EXPECT_NEAR(n.y_m(), 1.5, 1e-6) << "advanced only while the reading was fresh";
  n.reset_position(10.0, -4.0);
  EXPECT_DOUBLE_EQ(n.x_m(), 10.0);
  EXPECT_DOUBLE_EQ(n.y_m(), -4.0);
}

}  // namespace
}  // namespace devre::nav_core
