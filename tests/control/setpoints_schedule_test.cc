// The set-point schedule (setpoints/schedule.h), without DDS: experiment 1's steps, headings that
// carry over, repetition, and the section's checks (with the vehicle's maximum depth).

#include "setpoints/schedule.h"

#include <gtest/gtest.h>

#include <string>

namespace devre::setpoints_core {
namespace {

ConfigNode section(const std::string& yaml) { return ConfigNode::load_string(yaml, "setpoints.yaml"); }

TEST(Schedule, ExperimentOneStepsHoldFromTheirTime) {
  const Schedule s(ScheduleParams::from_config(
      section("steps:\n  - {at_s: 0, depth_m: 1}\n  - {at_s: 40, depth_m: 3}\n  - {at_s: 80, depth_m: 4}\n"), 200.0));
  EXPECT_EQ(s.depth_at(0.0), 1.0);
  EXPECT_EQ(s.depth_at(39.999), 1.0);
  EXPECT_EQ(s.depth_at(40.0), 3.0);
  EXPECT_EQ(s.depth_at(80.0), 4.0);
  EXPECT_EQ(s.depth_at(1e6), 4.0);  // not repeating: the last step holds
  EXPECT_FALSE(s.heading_at(10.0).has_value());
  EXPECT_FALSE(s.at(10.0).surge_mps.has_value());
}

TEST(Schedule, HeadingsCarryOverAndTheSurgeIsHeldThroughout) {
  const Schedule s(ScheduleParams::from_config(
      section("heading_deg: 90\nsurge_mps: 0.8\nsteps:\n  - {at_s: 0, depth_m: 2}\n"
              "  - {at_s: 10, depth_m: 2, heading_deg: 180}\n  - {at_s: 20, depth_m: 3}\n"),
      200.0));
  EXPECT_EQ(s.heading_at(5.0), 90.0);
  EXPECT_EQ(s.heading_at(15.0), 180.0);
  EXPECT_EQ(s.heading_at(25.0), 180.0);  // the step at 20 s gives none: the one before holds
  EXPECT_EQ(s.at(25.0).surge_mps, 0.8);
}

TEST(Schedule, RepeatingStartsAgainAfterTheLastHold) {
  const Schedule s(ScheduleParams::from_config(
      section("repeat: true\nhold_last_s: 5\nsteps:\n  - {at_s: 0, depth_m: 1}\n  - {at_s: 10, depth_m: 2}\n"), 200.0));
  EXPECT_EQ(s.depth_at(12.0), 2.0);
  EXPECT_EQ(s.depth_at(15.0), 1.0);  // cycle of 10 + 5 s
  EXPECT_EQ(s.depth_at(26.0), 2.0);
  // hold_last_s defaults to the first interval.
  const Schedule d(ScheduleParams::from_config(
      section("repeat: true\nsteps:\n  - {at_s: 0, depth_m: 1}\n  - {at_s: 10, depth_m: 2}\n"), 200.0));
  EXPECT_EQ(d.depth_at(19.0), 2.0);
  EXPECT_EQ(d.depth_at(20.0), 1.0);
}

void expect_error(const std::string& yaml, double max_depth_m, int line, const std::string& key) {
  try {
    ScheduleParams::from_config(section(yaml), max_depth_m);
    ADD_FAILURE() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(Schedule, BadSectionsAreRefusedAtTheirLineAndKey) {
  expect_error("steps:\n  - {at_s: 5, depth_m: 1}\n", 200.0, 2, "steps[0].at_s");               // not at 0
  expect_error("steps:\n  - {at_s: 0, depth_m: 1}\n  - {at_s: 0, depth_m: 2}\n", 200.0, 3, "steps[1].at_s");
  expect_error("steps:\n  - {at_s: 0, depth_m: 250}\n", 200.0, 2, "steps[0].depth_m");            // below the rating
  expect_error("steps:\n  - {at_s: 0, depth_m: 1, speed: 2}\n", 200.0, 2, "steps[0].speed");      // unknown key
  expect_error("steps: []\n", 200.0, 1, "steps");
  // The same depth passes with a deeper vehicle.
  EXPECT_NO_THROW(ScheduleParams::from_config(section("steps:\n  - {at_s: 0, depth_m: 250}\n"), 300.0));
}

}  // namespace
}  // namespace devre::setpoints_core
