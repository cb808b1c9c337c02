// The safety supervisor as a node, in lockstep beside the dynamics and the virtual thrusters
// (tests/data/scenarios/safety_nodes.yaml): a probe plays navigation, the leak detector, the low
// level and the operator. A leak warns (an event, the level WARN); a depth past the limit is an
// EMERGENCY and the propellers stop; a reset is refused while a rule holds and accepted after.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "lockstep_run.h"

namespace devre {
namespace {

TEST(SafetyNode, ALeakWarnsADepthPastTheLimitStopsThePropellersAndAResetWaitsForTheRulesToClear) {
  test::LockstepRun run("tests/data/scenarios/safety_nodes.yaml", 0.2);
  Writer<actuators::ThrusterCommand> cmd;
  Writer<nav::NavState> nav;
  Writer<sensors::Leak> leak;
  Writer<safety::SafetyRequest> request;
  Reader<safety::SafetyStatus> status;
  Reader<sim::AppliedThrusters> applied;
  Reader<mission::MissionEvent> events;
  std::map<std::uint64_t, int> level;                  // probe step -> the level last read
  std::map<std::uint64_t, std::vector<double>> speed;  // probe step -> the propellers' speeds
  std::vector<std::string> details;
  unsigned resets = 0;
  run.probe(
      50.0,
      [&](Context& ctx) {
        cmd = ctx.bus().writer(topics::kThrusterCommand, {common::SOURCE_VIRTUAL, "lowlevel"});
        nav = ctx.bus().writer(topics::kNavState, {common::SOURCE_VIRTUAL, "navigation"});
        leak = ctx.bus().writer(topics::kLeak, {common::SOURCE_VIRTUAL, "leak"});
        request = ctx.bus().writer(topics::kSafetyRequest, {common::SOURCE_REAL, "operator"});
        status = ctx.bus().reader(topics::kSafetyStatus, 256);
        applied = ctx.bus().reader(topics::kSimThrusters, 256);
        events = ctx.bus().reader(topics::kMissionEvents, 64);
      },
      [&](Context&, std::uint64_t k) {
        const double t = static_cast<double>(k) / 50.0;
        actuators::ThrusterCommand c;
        c.omega_radps({150.0, 150.0, 0.0, 0.0});
        cmd.write(c);
        nav::NavState n;
        n.heading_deg(10.0);
        n.depth_m(t >= 2.0 && t < 4.0 ? 6.0 : 1.0);  // past the 5 m limit from 2 s to 4 s
        nav.write(n);
        if (k % 10 == 0) {  // the detector at 5 Hz: wet from 1 s to 4 s
          sensors::Leak l;
          l.water(t >= 1.0 && t < 4.0);
          leak.write(l);
        }
        if (k == 150 || k == 225) {  // 3 s (the depth still past the limit) and 4.5 s (all clear)
          safety::SafetyRequest r;
          r.kind(safety::SAFETY_RESET);
          r.reason("test");
          request.write(r);
        }
        for (const auto& s : status.take()) {
          level[k] = static_cast<int>(s.level());
          resets = s.resets();
        }
        if (!level.count(k) && k > 0 && level.count(k - 1)) level[k] = level[k - 1];
        for (const auto& a : applied.take()) speed[k] = a.omega_radps();
        for (const auto& e : events.take()) {
          if (e.kind() == mission::EVENT_SAFETY) details.push_back(e.detail());
        }
      });
  ASSERT_TRUE(run.run(6.0));

  EXPECT_EQ(level.at(45), safety::SAFETY_OK) << "0.9 s: nothing holds";
  EXPECT_EQ(level.at(60), safety::SAFETY_WARN) << "1.2 s: the leak (read at 1.0 s) warns";
  EXPECT_NEAR(speed.at(90)[0], 150.0, 1e-9) << "1.8 s: a warning leaves the propellers alone";
  // The depth past the limit at 2.0 s: EMERGENCY at the supervisor's next step (10 Hz), and the
  // propellers at zero within their slew (150 rad/s at 600 rad/s^2: 0.25 s) and a period.
  const auto first_emergency = std::find_if(level.begin(), level.end(), [](const auto& kv) { return kv.second == 3; });
  ASSERT_NE(first_emergency, level.end());
  const double t_emergency = static_cast<double>(first_emergency->first) / 50.0;
  EXPECT_GE(t_emergency, 2.0);
  EXPECT_LE(t_emergency, 2.0 + 0.1 + 0.04) << "within a supervisor period (and the probe's read)";
  std::uint64_t zero_at = 0;
  for (const auto& [k, w] : speed) {
    if (static_cast<double>(k) / 50.0 > t_emergency && std::all_of(w.begin(), w.end(), [](double x) { return x == 0.0; })) {
      zero_at = k;
      break;
    }
  }
  ASSERT_GT(zero_at, 0u) << "the propellers never stopped";
  EXPECT_LE(static_cast<double>(zero_at) / 50.0 - t_emergency, 0.25 + 0.02 + 0.04);
  EXPECT_EQ(level.at(170), safety::SAFETY_EMERGENCY) << "3.4 s: the reset at 3 s was refused (max_depth holds)";
  EXPECT_EQ(run.health("safety").rejected(), 1u);
  EXPECT_NE(run.health("safety").last_reject().find("refused: max_depth, leak still hold"), std::string::npos)
      << run.health("safety").last_reject();
  EXPECT_EQ(level.at(215), safety::SAFETY_EMERGENCY) << "4.3 s: every rule clear, and the level holds";
  EXPECT_EQ(level.at(240), safety::SAFETY_OK) << "4.8 s: reset at 4.5 s";
  EXPECT_EQ(resets, 1u);
  EXPECT_NEAR(speed.at(295)[0], 150.0, 1e-9) << "5.9 s: the propellers obey again";
  ASSERT_EQ(details.size(), 3u);
  EXPECT_EQ(details[0], "leak: WARN: water in the hull");
  EXPECT_EQ(details[1], "max_depth: EMERGENCY: depth 6.00 m below the limit 5.00 m");
  EXPECT_EQ(details[2], "reset by operator: level OK");
}

}  // namespace
}  // namespace devre
