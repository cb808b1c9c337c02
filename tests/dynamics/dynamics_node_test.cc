// dynamics + thrusters as DDS participants: the vehicle moves under thruster set points, bad set
// points are rejected and counted, silence stops the propellers; and the same from the command
// line with `devre pub` and `devre echo`.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "eventually.h"
#include "scenario_host.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const int kDomain = std::stoi(test::domain());
const std::filesystem::path kScenario = std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/thruster_test.yaml";

using test::last_of;

class VehicleNodes : public test::ScenarioHostTest {
 protected:
  VehicleNodes() : ScenarioHostTest("scenarios/thruster_test.yaml", 0.2) {}
};

TEST_F(VehicleNodes, SurgeCommandMovesTheVehicleNorth) {
  Participant p(kDomain, "test-lowlevel");
  auto cmd = p.writer(topics::kThrusterCommand, {common::SOURCE_REAL, "lowlevel"});
  auto state = p.reader(topics::kSimState, 64);
  auto applied = p.reader(topics::kSimThrusters, 256);
  const auto start = last_of(state);
  for (int i = 0; i < 100; ++i) {  // 5 s at 20 Hz
    actuators::ThrusterCommand c;
    c.omega_radps({150.0, 150.0, 0.0, 0.0});
    cmd.write(c);
    std::this_thread::sleep_for(50ms);
  }
  const auto s = last_of(state);
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->position_E_m().x(), 1.0) << "5 s of 2 x 56 N surge";
  EXPECT_GT(s->linear_velocity_G_mps().x(), 0.5);
  EXPECT_LT(std::abs(s->position_E_m().y()), 0.2) << "equal thrust: no turn";
  EXPECT_LT(std::abs(s->orientation().yaw_rad()), 0.05);
  const auto a = last_of(applied);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->omega_radps()[0], 150.0, 1e-9);
  EXPECT_EQ(a->header().source(), common::SOURCE_VIRTUAL);
}

TEST_F(VehicleNodes, BadSetPointsAreRejectedAndSilenceStopsThePropellers) {
  Participant p(kDomain, "test-bad-lowlevel");
  auto cmd = p.writer(topics::kThrusterCommand, {common::SOURCE_REAL, "lowlevel"});
  auto applied = p.reader(topics::kSimThrusters, 256);
  auto health = p.reader(topics::kHealth, 512);
  for (int i = 0; i < 20; ++i) {
    actuators::ThrusterCommand c;
    c.omega_radps({i % 2 == 0 ? std::nan("") : 100.0, 100.0, 0.0, 0.0});
    cmd.write(c);
    actuators::ThrusterCommand wrong;
    wrong.omega_radps({1.0, 2.0});  // two entries for four thrusters
    cmd.write(wrong);
    std::this_thread::sleep_for(50ms);
  }
  for (const auto& a : applied.take()) {
    for (double w : a.omega_radps()) EXPECT_TRUE(std::isfinite(w));
  }
  std::this_thread::sleep_for(1s);  // silence: more than the 0.25 s timeout and a slew to zero
  const auto a = last_of(applied);
  ASSERT_TRUE(a.has_value());
  for (double w : a->omega_radps()) EXPECT_EQ(w, 0.0);
  std::uint64_t rejected = 0;
  std::string why;
  system::ComponentState state = system::STATE_ACTIVE;
  for (const auto& h : health.take()) {
    if (h.header().source_id() != "thrusters") continue;
    rejected = h.rejected();
    why = h.last_error();
    state = h.state();
  }
  EXPECT_GE(rejected, 20u) << "10 NaN and 20 wrongly sized set points";
  EXPECT_EQ(state, system::STATE_FAULT);
  EXPECT_NE(why.find("set points stopped"), std::string::npos) << why;
}

// A model that diverges (tests/data/vehicles/unstable.yaml: a heave damping far too stiff for
// its RK4 step; commands cannot do it, the model clamps them to the propellers' limits) puts the
// dynamics in FAULT for good, with why, and it publishes no more states: never one that is not
// finite.
class DivergingNodes : public test::ScenarioHostTest {
 protected:
  DivergingNodes() : ScenarioHostTest("tests/data/scenarios/diverging.yaml", 0.2) {}
};

TEST_F(DivergingNodes, ADivergingModelIsAFaultAndStopsPublishing) {
  Participant p(kDomain, "test-observer");
  auto state = p.reader(topics::kSimState, 4096);
  auto health = p.reader(topics::kHealth, 1024);
  std::optional<system::Health> dyn;
  ASSERT_TRUE(test::eventually([&] {
    for (auto& h : health.take()) {
      if (h.header().source_id() == "dynamics") dyn = h;
    }
    return dyn && dyn->state() == system::STATE_FAULT;
  }));
  EXPECT_NE(dyn->last_error().find("the model diverged"), std::string::npos) << dyn->last_error();
  EXPECT_EQ(dyn->errors(), 1u) << "reported once, not at every tick";
  state.take();
  std::this_thread::sleep_for(500ms);  // the stimulus: 10 periods of the 20 Hz dynamics
  EXPECT_TRUE(state.take().empty()) << "states after the divergence";
  EXPECT_EQ(p.counters().rejected.load(), 0u) << "no state that is not finite ever went out";
  for (auto& h : health.take()) {
    if (h.header().source_id() == "dynamics") {
      EXPECT_EQ(h.state(), system::STATE_FAULT) << "FAULT for good";
    }
  }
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
