// dynamics + thrusters as DDS participants: the vehicle moves under thruster set points, bad set
// points are rejected and counted, silence stops the propellers; and the same from the command
// line with `devre pub` and `devre echo`.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "eventually.h"
#include "lockstep_run.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());
const std::filesystem::path kScenario = std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/thruster_test.yaml";

using test::last_of;

// 20 Hz, as lowlevel: the probe plays the low level and reads what the vehicle does.
TEST(VehicleNodes, SurgeCommandMovesTheVehicleNorth) {
  test::LockstepRun run("scenarios/thruster_test.yaml", 0.2);
  Writer<actuators::ThrusterCommand> cmd;
  Reader<sim::State> state;
  Reader<sim::AppliedThrusters> applied;
  std::optional<sim::State> s;
  std::optional<sim::AppliedThrusters> a;
  run.probe(
      20.0,
      [&](Context& ctx) {
        cmd = ctx.bus().writer(topics::kThrusterCommand, {common::SOURCE_REAL, "lowlevel"});
        state = ctx.bus().reader(topics::kSimState, 64);
        applied = ctx.bus().reader(topics::kSimThrusters, 256);
      },
      [&](Context&, std::uint64_t) {
        actuators::ThrusterCommand c;
        c.omega_radps({150.0, 150.0, 0.0, 0.0});
        cmd.write(c);
        s = last_of(state);
        a = last_of(applied);
      });
  ASSERT_TRUE(run.run(5.0));
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->position_E_m().x(), 1.0) << "5 s of 2 x 56 N surge";
  EXPECT_GT(s->linear_velocity_G_mps().x(), 0.5);
  EXPECT_LT(std::abs(s->position_E_m().y()), 0.2) << "equal thrust: no turn";
  EXPECT_LT(std::abs(s->orientation().yaw_rad()), 0.05);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->omega_radps()[0], 150.0, 1e-9);
  EXPECT_EQ(a->header().source(), common::SOURCE_VIRTUAL);
}

// One second of bad set points (every other one NaN, and each followed by one of the wrong size),
// then silence: the bad are rejected and counted, never applied; after the 0.25 s timeout and the
// slew to zero the propellers are still and the thrusters say why.
TEST(VehicleNodes, BadSetPointsAreRejectedAndSilenceStopsThePropellers) {
  test::LockstepRun run("scenarios/thruster_test.yaml", 0.2);
  Writer<actuators::ThrusterCommand> cmd;
  Reader<sim::AppliedThrusters> applied;
  std::vector<sim::AppliedThrusters> all;
  run.probe(
      20.0,
      [&](Context& ctx) {
        cmd = ctx.bus().writer(topics::kThrusterCommand, {common::SOURCE_REAL, "lowlevel"});
        applied = ctx.bus().reader(topics::kSimThrusters, 256);
      },
      [&](Context&, std::uint64_t k) {
        if (k < 20) {
          actuators::ThrusterCommand c;
          c.omega_radps({k % 2 == 0 ? std::nan("") : 100.0, 100.0, 0.0, 0.0});
          cmd.write(c);
          actuators::ThrusterCommand wrong;
          wrong.omega_radps({1.0, 2.0});  // two entries for four thrusters
          cmd.write(wrong);
        }
        for (auto& x : applied.take()) all.push_back(std::move(x));
      });
  ASSERT_TRUE(run.run(2.0));
  ASSERT_FALSE(all.empty());
  for (const auto& a : all) {
    for (double w : a.omega_radps()) EXPECT_TRUE(std::isfinite(w));
  }
  for (double w : all.back().omega_radps()) EXPECT_EQ(w, 0.0);
  const HealthBook& thrusters = run.health("thrusters");
  EXPECT_EQ(thrusters.rejected(), 30u) << "10 NaN and 20 wrongly sized set points";
  EXPECT_TRUE(thrusters.fault());
  EXPECT_NE(thrusters.last_error().find("set points stopped"), std::string::npos) << thrusters.last_error();
}

// The thrusters' fault layer between the commands and the propellers
// (tests/data/scenarios/thruster_faults.yaml): what the propellers turn at, once they have slewed,
// is the faulted command, and each fault clears on time.
TEST(VehicleNodes, ThrusterFaultsActOnTheirThrusterForTheirInterval) {
  test::LockstepRun run("tests/data/scenarios/thruster_faults.yaml", 0.2);
  Writer<actuators::ThrusterCommand> cmd;
  Reader<sim::AppliedThrusters> applied;
  std::map<std::uint64_t, std::vector<double>> at;  // probe step -> the propellers' speeds
  run.probe(
      20.0,
      [&](Context& ctx) {
        cmd = ctx.bus().writer(topics::kThrusterCommand, {common::SOURCE_REAL, "lowlevel"});
        applied = ctx.bus().reader(topics::kSimThrusters, 256);
      },
      [&](Context&, std::uint64_t k) {
        actuators::ThrusterCommand c;
        if (k < 80) c.omega_radps({150.0, 150.0, 0.0, 0.0});
        else c.omega_radps({-100.0, -100.0, 20.0, 20.0});  // from 4 s, in the stuck fault
        cmd.write(c);
        if (auto a = last_of(applied)) at[k] = a->omega_radps();
      });
  ASSERT_TRUE(run.run(6.0));
  using V = std::vector<double>;
  EXPECT_EQ(at.at(19), (V{150, 150, 0, 0})) << "0.95 s: no fault yet";
  EXPECT_EQ(at.at(38), (V{150, 0, 0, 0})) << "1.9 s: thruster 1 failed";
  EXPECT_EQ(at.at(48), (V{150, 150, 0, 0})) << "2.4 s: cleared at 2 s";
  EXPECT_EQ(at.at(68), (V{75, 150, 0, 0})) << "3.4 s: thruster 0 at half its speed";
  EXPECT_EQ(at.at(79), (V{150, 150, 0, 0})) << "3.95 s: cleared at 3.5 s";
  EXPECT_EQ(at.at(98), (V{150, 150, 0, 0})) << "4.9 s: stuck at the last speeds, whatever the command";
  EXPECT_EQ(at.at(118), (V{-100, -100, 20, 20})) << "5.9 s: cleared at 5 s, the command obeyed";
}

// A model that diverges (tests/data/vehicles/unstable.yaml: a heave damping far too stiff for
// its RK4 step; commands cannot do it, the model clamps them to the propellers' limits) puts the
// dynamics in FAULT for good, with why, and it publishes no more states: never one that is not
// finite.
TEST(DivergingNodes, ADivergingModelIsAFaultAndStopsPublishing) {
  test::LockstepRun run("tests/data/scenarios/diverging.yaml", 0.2);
  Reader<sim::State> state;
  std::int64_t last_state_ns = -1;
  std::uint64_t probe_rejected = 0;
  run.probe(
      20.0, [&](Context& ctx) { state = ctx.bus().reader(topics::kSimState, 4096); },
      [&](Context& ctx, std::uint64_t) {
        if (!state.take().empty()) last_state_ns = ctx.now_ns();
        probe_rejected = ctx.bus().counters().rejected.load();
      });
  ASSERT_TRUE(run.run(5.0));
  const HealthBook& dyn = run.health("dynamics");
  EXPECT_TRUE(dyn.failed());
  EXPECT_NE(dyn.last_error().find("the model diverged"), std::string::npos) << dyn.last_error();
  EXPECT_EQ(dyn.errors(), 1u) << "reported once, not at every tick";
  EXPECT_LT(last_state_ns, s_to_ns(4.5)) << "states after the divergence: the last seen at " << ns_to_s(last_state_ns);
  EXPECT_EQ(probe_rejected, 0u) << "no state that is not finite ever went out";
}

// The sea (components.dynamics.disturbance) moves a vehicle that nothing drives: its yaw moment of
// 20 N m sd turns GARBI at tens of deg/s (at rest N = N_r r + N_rr r |r|: 0.86 rad/s for 20 N m),
// where still water leaves it still (SurgeCommandMovesTheVehicleNorth: no turn).
class SeaNodes : public test::ScenarioHostTest {
 protected:
  SeaNodes() : ScenarioHostTest("tests/data/scenarios/sea_idle.yaml", 0.2) {}
};

TEST_F(SeaNodes, TheSeaTurnsAnIdleVehicle) {
  Participant p(kDomain, "test-observer");
  auto state = p.reader(topics::kSimState, 256);
  double max_rate = 0;
  ASSERT_TRUE(test::eventually([&] {
    for (const auto& s : state.take()) {
      EXPECT_TRUE(std::isfinite(s.angular_velocity_G_radps().z()));
      max_rate = std::max(max_rate, std::abs(s.angular_velocity_G_radps().z()));
    }
    return max_rate > 1.0 * M_PI / 180.0;
  })) << "largest yaw rate " << max_rate * 180.0 / M_PI << " deg/s";
}

TEST(VehicleCli, PubDrivesTheVehicleAndEchoShowsIt) {
  test::Process run({DEVRE_EXECUTABLE, "run", kScenario.string(), "--domain", test::domain()});
  const auto pub = test::run({DEVRE_EXECUTABLE, "pub", std::string(topics::kThrusterCommand.info.name),
                              R"({"omega_radps": [150, 150, 0, 0]})", "--rate", "20", "--duration", "4", "--domain",
                              test::domain()},
                             15s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  const auto echo = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kSimState.info.name), "--count", "1",
                               "--json", "--timeout", "5", "--domain", test::domain()},
                              10s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto j = nlohmann::json::parse(echo.out);
  EXPECT_GT(j["position_E_m"]["x"].get<double>(), 0.5) << echo.out;
  EXPECT_EQ(j["header"]["source"], "SOURCE_VIRTUAL");
  run.signal(SIGTERM);
  EXPECT_TRUE(run.wait(3s));
  EXPECT_EQ(run.exit_code(), 0) << run.err();
  // A sample that does not fit the type is a usage error naming the field.
  const auto bad = test::run({DEVRE_EXECUTABLE, "pub", std::string(topics::kThrusterCommand.info.name),
                              R"({"omega": [1]})", "--domain", test::domain()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("omega: unknown field of devre::actuators::ThrusterCommand"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace devre
