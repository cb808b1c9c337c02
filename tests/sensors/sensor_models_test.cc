// The virtual sensor models against Table 1 and hand computations. Statistical tolerances
// follow from the sample size: 5 standard errors (a false failure about once in 1.7 million).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "devre/units.h"
#include "sensors/sensor_models.h"
#include "stats.h"

namespace devre::sensors_core {
namespace {

using test::Stats;
using test::stats;

// Checks that samples have the given mean and sigma within 5 standard errors.
void expect_distribution(const std::vector<double>& errors, double mean, double sigma) {
  const double n = static_cast<double>(errors.size());
  const Stats s = stats(errors);
  EXPECT_NEAR(s.mean, mean, 5.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(s.sigma, sigma, 5.0 * sigma / std::sqrt(2.0 * (n - 1.0)));
}

constexpr int kN = 20000;

TEST(Compass, ErrorHasTable1MeanAndSigma) {
  for (auto [mean, sigma] : {std::pair{2.9, 2.7133}, std::pair{-2.14, 4.14}}) {
    ErrorSource e(mean, sigma, 11);
    std::vector<double> errors;
    for (int i = 0; i < kN; ++i) errors.push_back(compass_heading_deg(M_PI, e.sample()) - 180.0);
    expect_distribution(errors, mean, sigma);
  }
}

TEST(Compass, HeadingWrapsAroundNorth) {
  EXPECT_NEAR(compass_heading_deg(0.0, -1.0), 359.0, 1e-12);
  EXPECT_NEAR(compass_heading_deg(2 * M_PI - 0.01, 1.0), std::fmod(360.0 - 0.01 * 180 / M_PI + 1.0, 360.0), 1e-9);
  EXPECT_NEAR(compass_heading_deg(-M_PI / 2, 0.0), 270.0, 1e-12);
  for (double d : {-720.5, -360.0, -1e-15, 0.0, 359.999999, 360.0, 725.0}) {
    const double w = wrap_360_deg(d);
    EXPECT_GE(w, 0.0) << d;
    EXPECT_LT(w, 360.0) << d;
  }
}

TEST(WaterSpeed, DeadZoneGivesNoResponse) {
  EXPECT_EQ(water_speed_reading_mps(0.049, 0.05, 0.3), 0.0);
  EXPECT_EQ(water_speed_reading_mps(-0.03, 0.05, -0.3), 0.0);
  EXPECT_DOUBLE_EQ(water_speed_reading_mps(0.06, 0.05, 0.01), 0.07);
}

TEST(WaterSpeed, ErrorHasTable1MeanAndSigma) {
  ErrorSource e(-0.02357, 0.02765, 5);
  std::vector<double> errors;
  for (int i = 0; i < kN; ++i) errors.push_back(water_speed_reading_mps(1.0, 0.05, e.sample()) - 1.0);
  expect_distribution(errors, -0.02357, 0.02765);
}

TEST(WaterSpeed, MeasuresSpeedThroughTheWater) {
  // 1 m/s north over ground with a 0.5 m/s current to the north: 0.5 m/s through the water.
  EXPECT_NEAR(relative_surge_mps({1.0, 0, 0, 0, 0.5, 0, 0}), 0.5, 1e-12);
  // Heading east, the north current is abeam and does not count.
  EXPECT_NEAR(relative_surge_mps({1.0, 0, 0, M_PI / 2, 0.5, 0, 0}), 1.0, 1e-12);
  // Heading south, into a north-going current.
  EXPECT_NEAR(relative_surge_mps({1.0, 0, 0, M_PI, 0.5, 0, 0}), 1.5, 1e-12);
}

TEST(Depth, PressureIsHydrostatic) {
  const Hydrostatics fresh{1.01325, 1000.0, 9.80665};  // fresh water, standard gravity
  EXPECT_NEAR(pressure_bar(fresh, 10.0), 1.01325 + 1000.0 * 9.80665 * 10.0 / 1e5, 1e-12);
  EXPECT_NEAR(depth_from_pressure_m(fresh, pressure_bar(fresh, 3.7), pressure_bar(fresh, 0.0)), 3.7, 1e-12);
  // Calibrated against another atmospheric pressure, depth shifts by the difference.
  EXPECT_NEAR(depth_from_pressure_m(fresh, pressure_bar(fresh, 3.0), 1.01325 + 0.0980665), 2.0, 1e-9);
}

TEST(Depth, ErrorInMetresHasTable1MeanAndSigma) {
  const Hydrostatics h;
  ErrorSource e(0.06767, 0.03336, 3);
  std::vector<double> errors;
  for (int i = 0; i < kN; ++i) {
    errors.push_back(depth_from_pressure_m(h, pressure_bar(h, 5.0 + e.sample()), h.atmospheric_pressure_bar) - 5.0);
  }
  expect_distribution(errors, 0.06767, 0.03336);
}

TEST(Bottle, DiveAndAscentByHand) {
  // V_h / V_b = 0.2 / 0.012 = 16.667: each bar of dive costs the bottle 16.667 bar.
  BottleModel b(0.2, 0.012, 200.0);
  EXPECT_DOUBLE_EQ(b.update(1.0), 200.0);               // first sample: no change yet
  EXPECT_NEAR(b.update(1.5), 200.0 - 0.5 * 0.2 / 0.012, 1e-9);  // dive 5 m
  EXPECT_NEAR(b.update(1.3), 200.0 - 0.5 * 0.2 / 0.012, 1e-9);  // ascent: valves vent, bottle unchanged
  EXPECT_NEAR(b.update(1.4), 190.0 + 0.0, 1e-9);        // dive again by 0.1 bar: 200 - 8.333 - 1.667
  EXPECT_NEAR(b.update(1.0), 190.0, 1e-9);              // surface
}

TEST(Bottle, OnlyTheNetDescentsCount) {
  // A saw-tooth between 1 and 2 bar, 10 times: 10 descents of 1 bar each.
  BottleModel b(0.1, 0.01, 200.0);
  for (int i = 0; i < 10; ++i) {
    b.update(1.0);
    b.update(2.0);
  }
  EXPECT_NEAR(b.bottle_bar(), 200.0 - 10 * 1.0 * 10.0, 1e-9);
}

TEST(ErrorSource, SameSeedSameStreamOtherSeedOtherStream) {
  ErrorSource a(0, 1, 42), b(0, 1, 42), c(0, 1, 43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.sample();
    EXPECT_EQ(x, b.sample());
    differs = differs || x != c.sample();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace devre::sensors_core
