// navigation and lowlevel as DDS participants: depth calibration, rejected samples, and the
// teleoperation deadman.

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "eventually.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());

class ControlNodes : public test::ScenarioHostTest {
 protected:
  ControlNodes() : ScenarioHostTest("tests/data/scenarios/control_nodes.yaml", 0.2) {}
};

using test::last_of;

TEST_F(ControlNodes, CalibrationShiftsDepthByTheZeroPressure) {
  Participant sensors(kDomain, "test-sensors");
  auto compass = sensors.writer(topics::kCompass, {common::SOURCE_REAL, "compass1"});
  auto depth = sensors.writer(topics::kDepthPressure, {common::SOURCE_REAL, "depth"});
  auto stranger = sensors.writer(topics::kCompass, {common::SOURCE_REAL, "compass9"});
  auto calibrate = sensors.writer(topics::kCalibrationCommand, {common::SOURCE_REAL, "console"});
  auto nav = sensors.reader(topics::kNavState, 64);
  auto health = sensors.reader(topics::kHealth, 256);
  const double rho_g = 1025.0 * 9.81;  // the vehicle file's water (garbi.yaml: dynamics.water_density_kgm3, gravity_mps2)
  const double p2m = 1.01325 + 2.0 * rho_g / 1e5;  // 2 m of that water
  auto feed = [&](std::chrono::milliseconds how_long) {
    const auto end = std::chrono::steady_clock::now() + how_long;
    while (std::chrono::steady_clock::now() < end) {
      sensors::Heading h;
      h.heading_deg(45.0 + 2.9);  // compass1's Table 1 bias, which navigation removes
      compass.write(h);
      sensors::Pressure p;
      p.pressure_bar(p2m);
      depth.write(p);
      std::this_thread::sleep_for(20ms);
    }
  };
  feed(2000ms);
  auto before = last_of(nav);
  ASSERT_TRUE(before.has_value());
  EXPECT_NEAR(before->depth_m(), 2.0 - 0.06767, 0.01);  // Table 1 depth bias removed
  EXPECT_NEAR(before->heading_deg(), 45.0, 0.5);
  EXPECT_FALSE(before->depth_calibrated());

  nav::Calibration c;
  c.kind(nav::CALIBRATE_ZERO_DEPTH_HERE);
  calibrate.write(c);
  feed(2000ms);
  auto after = last_of(nav);
  ASSERT_TRUE(after.has_value());
  EXPECT_TRUE(after->depth_calibrated());
  EXPECT_NEAR(before->depth_m() - after->depth_m(), 2.0, 0.01) << "zero moved from 1.01325 bar to the 2 m pressure";

  // The calibration in force is latched: a late joiner reads it.
  Participant late(kDomain, "late");
  auto cal = late.reader(topics::kNavCalibration, 4);
  std::optional<nav::Calibration> got;
  test::eventually([&] { return (got = last_of(cal)).has_value(); }, 2s);
  ASSERT_TRUE(got.has_value());
  EXPECT_NEAR(got->zero_depth_pressure_bar(), p2m, 1e-9);

  // A compass navigation does not know is rejected and counted, not fused.
  sensors::Heading h;
  h.heading_deg(200.0);
  stranger.write(h);
  feed(1200ms);
  std::uint64_t rejected = 0;
  for (const auto& hb : health.take()) {
    if (hb.header().source_id() == "navigation") rejected = hb.rejected();
  }
  EXPECT_GE(rejected, 1u);
  EXPECT_NEAR(last_of(nav)->heading_deg(), 45.0, 0.5);
}

TEST_F(ControlNodes, TeleopDeadmanStopsTheThrusters) {
  Participant console(kDomain, "test-console");
  auto teleop = console.writer(topics::kTeleop, {common::SOURCE_REAL, "console"});
  auto commands = console.reader(topics::kThrusterCommand, 256);
  auto send = [&](bool deadman, std::chrono::milliseconds how_long) {
    const auto end = std::chrono::steady_clock::now() + how_long;
    while (std::chrono::steady_clock::now() < end) {
      control::Teleop t;
      t.deadman(deadman);
      t.surge(0.5);
      teleop.write(t);
      std::this_thread::sleep_for(50ms);
    }
  };
  send(true, 1000ms);
  auto cmd = last_of(commands);
  ASSERT_TRUE(cmd.has_value());
  ASSERT_EQ(cmd->omega_radps().size(), 4u);
  EXPECT_GT(cmd->omega_radps()[0], 50.0) << "half surge demand drives both horizontal thrusters";
  EXPECT_GT(cmd->omega_radps()[1], 50.0);
  // Deadman released: zero at once.
  send(false, 500ms);
  cmd = last_of(commands);
  for (double w : cmd->omega_radps()) EXPECT_EQ(w, 0.0);
  // Deadman held, then the operator's samples stop: zero within the timeout and a period.
  send(true, 500ms);
  EXPECT_GT(last_of(commands)->omega_radps()[0], 50.0);
  std::this_thread::sleep_for(600ms);  // 0.3 s timeout + 0.05 s period, with margin
  commands.take();
  std::this_thread::sleep_for(200ms);
  cmd = last_of(commands);
  for (double w : cmd->omega_radps()) EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace devre
