// The safety supervisor and the run-time faults with real processes in real time
// (tests/data/scenarios/faults_cli.yaml): `devre fault` injects and clears a fault on a running
// device, refusing what the run cannot apply; `devre safety` shows the supervisor's state and
// resets it, refused while a rule holds; and a supervisor killed with -9 stops the propellers
// through the thrusters' safety timeout.

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "devre/runtime/bus.h"
#include "devre/runtime/topics.h"
#include "eventually.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const std::string kScenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/faults_cli.yaml";

test::Result devre(std::vector<std::string> args) { return test::devre_on_run(std::move(args)); }

TEST(SafetyProcesses, DevreFaultInjectsAndClearsAFaultAndDevreSafetyResetsOnlyWhenClear) {
  test::Process run({DEVRE_EXECUTABLE, "run", kScenario, "--domain", test::domain(), "--duration", "60"});
  Participant p(std::stoi(test::domain()), "test", Network::kLocal);
  auto depth = p.reader(topics::kDepthPressure, 256);
  double before = 0.0;  // the sensor's own reading before any fault
  ASSERT_TRUE(test::eventually(
      [&] {
        for (const auto& d : depth.take()) before = d.pressure_bar();
        return before > 0.0;
      },
      20s))
      << run.err();

  // What the run cannot apply is refused, with why, exit 2.
  auto r = devre({"fault", "dept", "stuck"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown device 'dept' (running devices: depth, leak, thrusters)"), std::string::npos) << r.err;
  r = devre({"fault", "depth", "frozen"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown fault kind 'frozen' (allowed for depth: bias, delayed, drift, garbage"), std::string::npos) << r.err;
  r = devre({"fault", "leak", "garbage"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'garbage' is not a fault of a switch"), std::string::npos) << r.err;
  r = devre({"fault", "depth", "bias"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bias needs its offset"), std::string::npos) << r.err;

  // A wrong reading for 2 s: exactly the value, then the sensor's own again (near its last before).
  for (const auto& d : depth.take()) before = d.pressure_bar();
  r = devre({"fault", "depth", "wrong", "2.5", "--for", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("depth wrong value 2.5 from "), std::string::npos) << r.out;
  std::vector<double> seen;
  const auto read = [&] {
    for (const auto& d : depth.take()) seen.push_back(d.pressure_bar());
  };
  ASSERT_TRUE(test::eventually([&] { read(); return !seen.empty() && seen.back() == 2.5; }, 5s));
  ASSERT_TRUE(test::eventually([&] { read(); return seen.back() != 2.5; }, 5s)) << "cleared on time";
  EXPECT_NEAR(seen.back(), before, 0.05) << "the sensor's own reading, the vehicle settling at its floating depth";
  r = devre({"fault", "depth", "wrong", "3", "--for", "1", "--at", "0"});
  EXPECT_EQ(r.exit_code, 0) << "one in the past, no overlap: " << r.err;

  // The leak: the supervisor warns, refuses a reset while it holds, accepts one when it has cleared.
  r = devre({"fault", "leak", "wrong", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = devre({"fault", "leak", "stuck"});
  EXPECT_EQ(r.exit_code, 2) << "one fault per device at a time";
  EXPECT_NE(r.err.find("overlaps leak wrong from"), std::string::npos) << r.err;
  test::Result status{};
  ASSERT_TRUE(test::eventually(
      [&] {
        status = devre({"safety"});
        return status.out.rfind("level WARN", 0) == 0;
      },
      30s, 200ms))  // a behaviour, not a deadline: each `devre safety` may wait up to 10 s for discovery
      << "last `devre safety`: exit " << status.exit_code << "\n" << status.out << status.err;
  EXPECT_NE(devre({"safety"}).out.find("leak (WARN) at "), std::string::npos);
  r = devre({"safety", "reset", "--reason", "test"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("refused: leak still holds"), std::string::npos) << r.err;
  r = devre({"fault", "leak", "clear"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("leak cleared at "), std::string::npos) << r.out;
  ASSERT_TRUE(test::eventually([&] { return devre({"safety"}).out.find("holding now") == std::string::npos; }, 10s, 200ms));
  r = devre({"safety", "reset"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("reset: level OK", 0), 0u) << r.out;
  run.signal(SIGINT);
  ASSERT_TRUE(run.wait(15s));
  EXPECT_EQ(run.exit_code(), 0) << run.err();
  EXPECT_NE(run.err().find("depth: faults now depth wrong value 2.5"), std::string::npos) << run.err();
}

TEST(SafetyProcesses, AKilledSupervisorStopsThePropellersThroughTheThrustersTimeout) {
  test::Process vehicle({DEVRE_EXECUTABLE, "node", "--scenario", kScenario, "--component", "dynamics", "--component",
                         "thrusters", "--domain", test::domain()});
  test::Process supervisor({DEVRE_EXECUTABLE, "node", "--scenario", kScenario, "--component", "safety", "--domain",
                            test::domain()});
  Participant p(std::stoi(test::domain()), "test", Network::kLocal);
  auto cmd = p.writer(topics::kThrusterCommand, {common::SOURCE_VIRTUAL, "lowlevel"});
  auto applied = p.reader(topics::kSimThrusters, 256);
  std::atomic<bool> stop{false};
  std::thread lowlevel([&] {  // the low level's stand-in: set points at 20 Hz
    while (!stop) {
      actuators::ThrusterCommand c;
      c.omega_radps({150.0, 150.0, 0.0, 0.0});
      cmd.write(c);
      std::this_thread::sleep_for(50ms);
    }
  });
  std::vector<double> last;
  const auto latest = [&] {
    for (const auto& a : applied.take()) last = a.omega_radps();
    return last;
  };
  EXPECT_TRUE(test::eventually([&] { return latest().size() == 4 && last[0] == 150.0; }, 30s))
      << vehicle.err() << supervisor.err();
  supervisor.signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  EXPECT_TRUE(test::eventually([&] { return latest().size() == 4 && last[0] == 0.0 && last[1] == 0.0; }, 10s));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("propellers at zero %.2f s after the supervisor was killed\n", took);
  EXPECT_GT(took, 0.8) << "before the safety timeout (1 s): not the timeout's doing";
  EXPECT_LT(took, 3.0) << "the timeout (1 s) and the slew (0.25 s), with room for a loaded machine";
  stop = true;
  lowlevel.join();
  vehicle.signal(SIGINT);
  ASSERT_TRUE(vehicle.wait(15s));
  EXPECT_NE(vehicle.err().find("the supervisor is gone"), std::string::npos) << vehicle.err();
}

}  // namespace
}  // namespace devre
