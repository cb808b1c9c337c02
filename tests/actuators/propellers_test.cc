// The virtual propellers without DDS: top speed, slew rate, stop on silence, the limited flags.

#include <gtest/gtest.h>

#include <cmath>

#include "actuators/propellers.h"

namespace devre::actuators_core {
namespace {

TEST(Propellers, FollowTheSetPointAtTheSlewRateAndReportSlewing) {
  Propellers p({{100.0, 50.0}, {100.0, 200.0}});
  p.command({40.0, -40.0});
  p.advance(0.5);  // 25 and 100 rad/s of slew allowed
  EXPECT_DOUBLE_EQ(p.applied()[0], 25.0);
  EXPECT_DOUBLE_EQ(p.applied()[1], -40.0);
  EXPECT_EQ(p.limited(), (std::vector<bool>{true, false}));
  p.advance(0.5);
  EXPECT_DOUBLE_EQ(p.applied()[0], 40.0);
  EXPECT_EQ(p.limited(), (std::vector<bool>{false, false}));
}

TEST(Propellers, SetPointsBeyondTheTopSpeedAreClippedAndFlagged) {
  Propellers p({{100.0, 1e6}});
  p.command({250.0});
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.applied()[0], 100.0);
  EXPECT_EQ(p.limited(), std::vector<bool>{true});
  p.command({-250.0});
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.applied()[0], -100.0);
}

TEST(Propellers, StopRampsToZeroAtTheSlewRate) {
  Propellers p({{100.0, 40.0}});
  p.command({80.0});
  for (int i = 0; i < 20; ++i) p.advance(0.1);
  ASSERT_DOUBLE_EQ(p.applied()[0], 80.0);
  p.stop();
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.applied()[0], 40.0) << "40 rad/s^2 for 1 s";
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.applied()[0], 0.0);
  p.advance(1.0);
  EXPECT_DOUBLE_EQ(p.applied()[0], 0.0) << "no overshoot";
}

TEST(Propellers, BadCommandsAndLimitsThrow) {
  EXPECT_THROW(Propellers({{0.0, 1.0}}), std::invalid_argument);
  Propellers p({{100.0, 40.0}, {100.0, 40.0}});
  EXPECT_THROW(p.command({1.0}), std::invalid_argument);
  EXPECT_THROW(p.command({1.0, std::nan("")}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(p.targets()[0], 0.0) << "a rejected command changes nothing";
}

}  // namespace
}  // namespace devre::actuators_core
