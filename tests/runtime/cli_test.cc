// The devre executable as a user runs it: run, stop with SIGTERM, echo and topics on the
// smoke scenario's live traffic.

#include <gtest/gtest.h>
#include <unistd.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "devre/runtime/topics.h"
#include "eventually.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const std::string kSmoke = std::string(DEVRE_SOURCE_DIR) + "/scenarios/smoke.yaml";

// `devre echo --json` output: one sample per line.
std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::istringstream lines(text);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(lines, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(Cli, SigtermStopsEveryComponentWithinTwoSeconds) {
  test::Process run({DEVRE_EXECUTABLE, "run", kSmoke, "--domain", test::domain()});
  // Every component active ("running ..." is logged after the last one started).
  ASSERT_TRUE(test::eventually([&] { return run.err().find("info running ") != std::string::npos; }, 10s)) << run.err();
  ASSERT_TRUE(run.running()) << run.err();
  const auto t0 = std::chrono::steady_clock::now();
  run.signal(SIGTERM);
  ASSERT_TRUE(run.wait(2s)) << "still running 2 s after SIGTERM\n" << run.err();
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(run.exit_code(), 0) << run.err();
  EXPECT_LT(elapsed, 2s);
  const std::string err = run.err();
  EXPECT_NE(err.find("clock stopped"), std::string::npos) << err;
  EXPECT_NE(err.find("monitor stopped"), std::string::npos) << err;
}

TEST(Cli, SigintStopsToo) {
  test::Process run({DEVRE_EXECUTABLE, "run", kSmoke, "--domain", test::domain()});
  ASSERT_TRUE(test::eventually([&] { return run.err().find("info running ") != std::string::npos; }, 10s)) << run.err();
  run.signal(SIGINT);
  ASSERT_TRUE(run.wait(2s));
  EXPECT_EQ(run.exit_code(), 0) << run.err();
}

TEST(Cli, DurationEndsTheRun) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = test::run({DEVRE_EXECUTABLE, "run", kSmoke, "--domain", test::domain(), "--duration", "1.5"}, 10s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 1500ms);
}

// Bad input can be injected from the command line: NaN, Infinity and -Infinity are numbers to
// `devre pub`, and reach a reader as such.
TEST(Cli, PubInjectsNonFiniteNumbers) {
  test::Process echo({DEVRE_EXECUTABLE, "echo", std::string(topics::kSetpoint.info.name), "--count", "1", "--json",
                      "--timeout", "10", "--domain", test::domain()});
  const auto pub = test::run({DEVRE_EXECUTABLE, "pub", std::string(topics::kSetpoint.info.name),
                              R"({"depth_m": NaN, "surge_mps": -Infinity, "sway_mps": Infinity, "heading_deg": 1.5})",
                              "--domain", test::domain(), "--rate", "5", "--duration", "4"},
                             15s);
  EXPECT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_TRUE(echo.wait(15s));
  ASSERT_EQ(echo.exit_code(), 0) << echo.err();
  const auto j = nlohmann::json::parse(echo.out());
  EXPECT_TRUE(j["depth_m"].is_null()) << echo.out();  // JSON shows a number that is not finite as null
  EXPECT_TRUE(j["surge_mps"].is_null());
  EXPECT_DOUBLE_EQ(j["heading_deg"].get<double>(), 1.5);
  // Inside a string the words are text.
  const auto text = test::run({DEVRE_EXECUTABLE, "pub", std::string(topics::kSetpoint.info.name), R"({"depth_m": "NaN"})",
                               "--domain", test::domain()},
                              10s);
  EXPECT_EQ(text.exit_code, 2) << "a string is not a number";
}

TEST(Cli, EchoAndTopicsShowTheSmokeTraffic) {
  test::Process run({DEVRE_EXECUTABLE, "run", kSmoke, "--domain", test::domain()});
  const auto echo = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kSimClock.info.name), "--count", "3",
                               "--json", "--timeout", "8", "--domain", test::domain()},
                              15s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto samples = json_lines(echo.out);
  ASSERT_EQ(samples.size(), 3u) << echo.out;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i]["header"]["seq"].get<std::uint64_t>(), samples[i - 1]["header"]["seq"].get<std::uint64_t>() + 1);
    EXPECT_GT(samples[i]["scenario_time_ns"].get<std::int64_t>(), samples[i - 1]["scenario_time_ns"].get<std::int64_t>());
  }
  EXPECT_EQ(samples[0]["header"]["source_id"], "clock");

  const auto health = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kHealth.info.name), "--count", "1",
                                 "--from", "monitor", "--timeout", "8", "--domain", test::domain()},
                                15s);
  ASSERT_EQ(health.exit_code, 0) << health.err;
  EXPECT_NE(health.out.find("kind: \"monitor\""), std::string::npos) << health.out;
  EXPECT_NE(health.out.find("state: \"STATE_ACTIVE\""), std::string::npos) << health.out;

  const auto list = test::run({DEVRE_EXECUTABLE, "topics", "--wait", "2", "--domain", test::domain()}, 15s);
  ASSERT_EQ(list.exit_code, 0) << list.err;
  std::istringstream table(list.out);
  bool clock_row = false, health_row = false;
  for (std::string line; std::getline(table, line);) {
    if (line.rfind(std::string(topics::kSimClock.info.name) + " ", 0) == 0) {
      clock_row = true;
      EXPECT_NE(line.find(std::string(topics::kSimClock.info.type_name)), std::string::npos) << line;
      char host[256] = {};
      ::gethostname(host, sizeof host - 1);
      const std::string h(host);
      EXPECT_NE(line.find("1 (clock@" + h + ") | 1 (monitor@" + h + ")"), std::string::npos) << "name@host: " << line;
    }
    if (line.rfind(std::string(topics::kHealth.info.name) + " ", 0) == 0) health_row = true;
  }
  EXPECT_TRUE(clock_row) << list.out;
  EXPECT_TRUE(health_row) << list.out;
  run.signal(SIGTERM);
  EXPECT_TRUE(run.wait(3s));
  EXPECT_EQ(run.exit_code(), 0);
}

// `devre latency` on a running closed loop (experiment 1's components in real time): the chain from
// each sensor sample to the propellers' applied speeds, and the components' own reactions from
// their heartbeats; one line for a topic that is not one, exit 1 when no chain runs.
TEST(Cli, LatencyMeasuresTheRunningChain) {
  const auto bad = test::run({DEVRE_EXECUTABLE, "latency", "--to", "no/such", "--domain", test::domain()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  const std::string nav(topics::kNavState.info.name);
  const auto same = test::run({DEVRE_EXECUTABLE, "latency", "--topic", nav, "--to", nav, "--domain", test::domain()});
  EXPECT_EQ(same.exit_code, 2);
  const auto quiet = test::run({DEVRE_EXECUTABLE, "latency", "--duration", "1", "--domain", test::domain()}, 15s);
  EXPECT_EQ(quiet.exit_code, 1);
  EXPECT_NE(quiet.err.find("is a chain running on domain " + test::domain()), std::string::npos) << quiet.err;

  test::Process run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/virtual_depth_short.yaml",
                     "--domain", test::domain()});
  const auto r = test::run({DEVRE_EXECUTABLE, "latency", "--duration", "6", "--domain", test::domain()}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(whole run +sensor -> sim/thrusters +n +(\d+) +p50 +([0-9.]+) us)"))) << r.out;
  EXPECT_GE(std::stoi(m[1]), 20) << "10 Hz sensors for seconds";
  // On their periods (20 Hz navigation and low level, 50 Hz propellers) a sample waits for them:
  // more than a millisecond, less than the 0.2 s the three periods and the truth's age add up to.
  EXPECT_GT(std::stod(m[2]), 1000.0);
  EXPECT_LT(std::stod(m[2]), 200000.0);
  EXPECT_NE(r.out.find("navigation (own)"), std::string::npos) << r.out;
  run.signal(SIGTERM);
  EXPECT_TRUE(run.wait(5s));
}

// A lockstep run in one process has no shared memory (its participants' data stays inside the
// process); a tool in another process still reaches its components, over UDP on loopback.
TEST(Cli, ToolsReachALockstepRunInOneProcess) {
  test::Process run({DEVRE_EXECUTABLE, "run", kSmoke, "--clock", "lockstep", "--speed", "1", "--duration", "60",
                     "--domain", test::domain()});
  const auto health = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kHealth.info.name), "--count", "1",
                                 "--from", "monitor", "--timeout", "10", "--domain", test::domain()},
                                20s);
  ASSERT_EQ(health.exit_code, 0) << health.err << run.err();
  EXPECT_NE(health.out.find("kind: \"monitor\""), std::string::npos) << health.out;
  const auto clock = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kSimClock.info.name), "--count", "2",
                                "--json", "--from", "clock", "--timeout", "10", "--domain", test::domain()},
                               20s);
  ASSERT_EQ(clock.exit_code, 0) << clock.err;
  const auto samples = json_lines(clock.out);
  ASSERT_EQ(samples.size(), 2u) << clock.out;
  EXPECT_TRUE(samples[0]["lockstep"].get<bool>());
  EXPECT_GT(samples[1]["scenario_time_ns"].get<std::int64_t>(), samples[0]["scenario_time_ns"].get<std::int64_t>());
  run.signal(SIGTERM);
  EXPECT_TRUE(run.wait(3s));
  EXPECT_EQ(run.exit_code(), 0) << run.err();
}

TEST(Cli, EchoRejectsAnUnknownTopic) {
  const auto r = test::run({DEVRE_EXECUTABLE, "echo", "no/such_topic", "--domain", test::domain()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown topic 'no/such_topic'"), std::string::npos) << r.err;
}

TEST(Cli, EchoTimesOutWhenNothingIsPublished) {
  const auto r = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kNavState.info.name), "--count", "1",
                            "--timeout", "1", "--domain", test::domain()},
                           10s);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("0 of 1 samples"), std::string::npos) << r.err;
}

TEST(Cli, NodeHostsOneSiteOfADeployment) {
  test::Process node({DEVRE_EXECUTABLE, "node", "--scenario", kSmoke, "--component", "clock", "--domain",
                      test::domain(), "--duration", "4"});
  const auto echo = test::run({DEVRE_EXECUTABLE, "echo", std::string(topics::kSimClock.info.name), "--count", "2",
                               "--timeout", "6", "--domain", test::domain()},
                              10s);
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  ASSERT_TRUE(node.wait(8s));
  EXPECT_EQ(node.exit_code(), 0) << node.err();
  EXPECT_EQ(node.err().find("monitor (monitor) active"), std::string::npos) << "node hosted more than asked";
}

}  // namespace
}  // namespace devre
