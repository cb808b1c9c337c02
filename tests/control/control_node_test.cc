// navigation and lowlevel as DDS participants in lockstep scenario time: depth calibration,
// rejected samples, and the teleoperation deadman. The test's probe plays the sensors, the
// operator and the thrusters' reader.

#include <gtest/gtest.h>

#include "lockstep_run.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
using test::last_of;
const int kDomain = std::stoi(test::domain());
constexpr const char* kScenario = "tests/data/scenarios/control_nodes.yaml";

TEST(ControlNodes, CalibrationShiftsDepthByTheZeroPressure) {
  const double rho_g = 1025.0 * 9.81;  // the vehicle file's water (garbi.yaml: dynamics.water_density_kgm3, gravity_mps2)
  const double p2m = 1.01325 + 2.0 * rho_g / 1e5;  // 2 m of that water
  test::LockstepRun run(kScenario, 0.2);
  Writer<sensors::Heading> compass, stranger;
  Writer<sensors::Pressure> depth;
  Writer<nav::Calibration> calibrate;
  Reader<nav::NavState> nav;
  std::optional<nav::NavState> before, after, last;
  // 50 Hz: 0-2 s the vehicle at 2 m heading 45 deg; at 2 s the operator zeroes the depth there;
  // at 4 s a compass navigation does not know says 200 deg; the run ends at 5.2 s.
  run.probe(
      50.0,
      [&](Context& ctx) {
        compass = ctx.bus().writer(topics::kCompass, {common::SOURCE_REAL, "compass1"});
        depth = ctx.bus().writer(topics::kDepthPressure, {common::SOURCE_REAL, "depth"});
        stranger = ctx.bus().writer(topics::kCompass, {common::SOURCE_REAL, "compass9"});
        calibrate = ctx.bus().writer(topics::kCalibrationCommand, {common::SOURCE_REAL, "console"});
        nav = ctx.bus().reader(topics::kNavState, 64);
      },
      [&](Context&, std::uint64_t k) {
        if (k == 100) {
          before = last_of(nav);
          nav::Calibration c;
          c.kind(nav::CALIBRATE_ZERO_DEPTH_HERE);
          calibrate.write(c);
        }
        if (k == 200) {
          after = last_of(nav);
          sensors::Heading h;
          h.heading_deg(200.0);
          stranger.write(h);
        }
        sensors::Heading h;
        h.heading_deg(45.0 + 2.9);  // compass1's Table 1 bias, which navigation removes
        compass.write(h);
        sensors::Pressure p;
        p.pressure_bar(p2m);
        depth.write(p);
        last = last_of(nav);
      });
  ASSERT_TRUE(run.run(5.2, test::LockstepRun::After::kKeep));

  ASSERT_TRUE(before.has_value());
  EXPECT_NEAR(before->depth_m(), 2.0 - 0.06767, 0.01);  // Table 1 depth bias removed
  EXPECT_NEAR(before->heading_deg(), 45.0, 0.5);
  EXPECT_FALSE(before->depth_calibrated());
  ASSERT_TRUE(after.has_value());
  EXPECT_TRUE(after->depth_calibrated());
  EXPECT_NEAR(before->depth_m() - after->depth_m(), 2.0, 0.01) << "zero moved from 1.01325 bar to the 2 m pressure";

  // A compass navigation does not know is rejected and counted, not fused.
  EXPECT_GE(run.health("navigation").rejected(), 1u);
  ASSERT_TRUE(last.has_value());
  EXPECT_NEAR(last->heading_deg(), 45.0, 0.5);

  // The calibration in force is latched: a late joiner reads it.
  Participant late(kDomain, "late");
  auto cal = late.reader(topics::kNavCalibration, 4);
  std::optional<nav::Calibration> got;
  // In lockstep the latched writer keeps its whole history (keep all): the late joiner gets the
  // calibration at the start, then the one in force, in order; the newest is what counts.
  test::eventually(
      [&] {
        if (auto c = last_of(cal)) got = c;
        return got && std::abs(got->zero_depth_pressure_bar() - p2m) < 1e-9;
      },
      5s);
  run.stop();
  ASSERT_TRUE(got.has_value());
  EXPECT_NEAR(got->zero_depth_pressure_bar(), p2m, 1e-9);
}

TEST(ControlNodes, TeleopDeadmanStopsTheThrusters) {
  test::LockstepRun run(kScenario, 0.2);
  Writer<control::Teleop> teleop;
  Reader<actuators::ThrusterCommand> commands;
  struct Seen {
    std::int64_t now_ns;
    std::vector<double> omega_radps;
  };
  std::vector<Seen> seen;
  // 20 Hz: deadman held with half surge 0-1 s, released 1-1.5 s, held 1.5-2 s, then the
  // operator's samples stop (the last at 1.95 s); the run ends at 3 s.
  run.probe(
      20.0,
      [&](Context& ctx) {
        teleop = ctx.bus().writer(topics::kTeleop, {common::SOURCE_REAL, "console"});
        commands = ctx.bus().reader(topics::kThrusterCommand, 256);
      },
      [&](Context& ctx, std::uint64_t k) {
        if (k < 40) {  // the last at 1.95 s
          control::Teleop t;
          t.deadman(k < 20 || k >= 30);
          t.surge(0.5);
          teleop.write(t);
        }
        if (auto c = last_of(commands)) seen.push_back({ctx.now_ns(), c->omega_radps()});
      });
  ASSERT_TRUE(run.run(3.0));

  auto at = [&](double t_s) -> const Seen& {
    const Seen* s = &seen.front();
    for (const auto& x : seen) {
      if (x.now_ns <= s_to_ns(t_s)) s = &x;
    }
    return *s;
  };
  ASSERT_FALSE(seen.empty());
  ASSERT_EQ(at(1.0).omega_radps.size(), 4u);
  EXPECT_GT(at(1.0).omega_radps[0], 50.0) << "half surge demand drives both horizontal thrusters";
  EXPECT_GT(at(1.0).omega_radps[1], 50.0);
  // Deadman released: zero at the next period.
  for (double w : at(1.5).omega_radps) EXPECT_EQ(w, 0.0);
  EXPECT_GT(at(2.0).omega_radps[0], 50.0);
  // Deadman held, then the operator's samples stop at 1.95 s. lowlevel takes the last one at its
  // step of 2.0 s; it is stale once older than the 0.3 s timeout, at the step of 2.35 s, whose
  // zero the probe sees at 2.4 s. Until the timeout the thrust goes on; from then on it is zero.
  EXPECT_GT(at(2.3).omega_radps[0], 50.0) << "within the timeout the last teleop still commands";
  for (const auto& s : seen) {
    if (s.now_ns < s_to_ns(2.0 + 0.3 + 0.05 + 0.05)) continue;
    for (double w : s.omega_radps) EXPECT_EQ(w, 0.0) << "at " << ns_to_s(s.now_ns) << " s";
  }
}

}  // namespace
}  // namespace devre
