// Real mode end to end, on real pseudo-terminals, real processes and a real bus (in real time:
// hardware runs on the wall clock). The vehicle emulator stands in for GARBI's electronics; the
// devre executable runs tests/data/scenarios/real_depth_short.yaml, every sensor and the
// thrusters behind their drivers.
// - Experiment 1 against `devre emulate`: each depth reached within 0.2 m and held; every sample
//   on the sensor topics says SOURCE_REAL; the simulator's dynamics idles (sim/state is only the
//   emulator's truth).
// - A cable pulled (the emulator in this process closes compass1's terminal): the driver's
//   heartbeat says so within a second, and it recovers when the terminal is back; the run then
//   killed with SIGKILL: the thruster board's watchdog stops the propellers.
// - compass1 swapped to its virtual twin (fed by the emulator's truth) and back by `devre source`:
//   no gap in its samples longer than one period, navigation's heading stays within the compass'
//   noise of the truth.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "devre/runtime/bus.h"
#include "devre/runtime/scenario.h"
#include "emulator_setup.h"
#include "eventually.h"
#include "process.h"
#include "registry.h"
#include "sensors/table1.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
using steady = std::chrono::steady_clock;

const std::string kScenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/real_depth_short.yaml";
const std::filesystem::path kOut = "out/real_depth_short";

int domain() { return std::stoi(test::domain()); }

bool ports_open() {
  for (const char* d : {"compass1", "compass2", "speed1", "speed2", "depth", "bottle", "thrusters"}) {
    if (!std::filesystem::exists(kOut / "tty" / d)) return false;
  }
  return true;
}

std::string run_ok(std::vector<std::string> argv) {
  const auto r = test::run(std::move(argv), 60s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

// A CSV as rows of fields, header first.
std::vector<std::vector<std::string>> csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    rows.push_back(f);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(RealMode, ARealSourceRefusesLockstepNamingTheLine) {
  const auto mode = test::run({DEVRE_EXECUTABLE, "run", kScenario, "--clock", "lockstep", "--domain", test::domain()});
  EXPECT_EQ(mode.exit_code, 2);
  EXPECT_NE(mode.err.find("real_depth_short.yaml:7:1: mode: source real"), std::string::npos) << mode.err;
  const auto hybrid = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/hybrid_dock.yaml",
                                 "--clock", "lockstep", "--domain", test::domain()});
  EXPECT_EQ(hybrid.exit_code, 2);
  EXPECT_NE(hybrid.err.find("hybrid_dock.yaml:50:14: sensors.compass1.source: source real"), std::string::npos)
      << hybrid.err;
  EXPECT_EQ(std::count(hybrid.err.begin(), hybrid.err.end(), '\n'), 1) << "one line";
}

TEST(RealMode, TheEmulatorRefusesBadOptionsInOneLine) {
  const auto bad = test::run({DEVRE_EXECUTABLE, "emulate", kScenario, "--unplug", "compass9@1:2"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no emulated device 'compass9'"), std::string::npos) << bad.err;
  const auto form = test::run({DEVRE_EXECUTABLE, "emulate", kScenario, "--unplug", "compass1"});
  EXPECT_EQ(form.exit_code, 2);
  EXPECT_NE(form.err.find("expected DEVICE@T:D"), std::string::npos) << form.err;
  const auto none = test::run({DEVRE_EXECUTABLE, "emulate", std::string(DEVRE_SOURCE_DIR) + "/scenarios/smoke.yaml"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no sensor or actuator has a driver"), std::string::npos) << none.err;
}

TEST(RealMode, ExperimentOneAgainstTheEmulatorReachesEachDepthWithRealSamplesOnly) {
  std::filesystem::remove_all(kOut);
  test::Process emulator({DEVRE_EXECUTABLE, "emulate", kScenario, "--domain", test::domain()});
  ASSERT_TRUE(test::eventually(ports_open, 10s)) << emulator.err();
  const auto r = test::run({DEVRE_EXECUTABLE, "run", kScenario, "--domain", test::domain()}, 160s);
  emulator.signal(SIGTERM);
  ASSERT_TRUE(emulator.wait(10s));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("every actuator is real: the simulated vehicle idles"), std::string::npos) << r.err;
  EXPECT_EQ(emulator.exit_code(), 0) << emulator.err();

  // Each depth reached and held, as experiment 1 in virtual mode (experiment1_test).
  const auto rows = csv([] {
    std::ifstream in(kOut / "depth.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }());
  ASSERT_GT(rows.size(), 900u) << "10 Hz for 100 s";
  ASSERT_EQ(rows[0], (std::vector<std::string>{"t_s", "depth_sensor_m", "setpoint_m", "nav_depth_m"}));
  for (const auto& [from, to, depth] : {std::tuple{0.0, 50.0, 1.0}, std::tuple{50.0, 100.0, 3.0}}) {
    SCOPED_TRACE("set point " + std::to_string(depth) + " m");
    double worst = 0, sum = 0;
    int n = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i].size() < 4 || rows[i][3].empty()) continue;
      const double t = std::stod(rows[i][0]);
      if (t < from + 40.0 || t >= to - 1.0) continue;
      worst = std::max(worst, std::abs(std::stod(rows[i][3]) - depth));
      sum += std::stod(rows[i][1]);
      ++n;
    }
    ASSERT_GT(n, 50);
    EXPECT_LT(worst, 0.2) << "navigation depth left the 0.2 m band after settling";
    EXPECT_LT(std::abs(sum / n - depth), 0.2) << "mean raw reading";
  }

  // The recording: every sensor sample real, sim/state only the emulator's truth.
  const std::string mcap = (kOut / "run.mcap").string();
  for (const auto* info : {&topics::kCompass.info, &topics::kWaterSpeed.info, &topics::kDepthPressure.info,
                           &topics::kBottlePressure.info}) {
    const std::string topic(info->name);
    SCOPED_TRACE(topic);
    const auto t = csv(run_ok({DEVRE_EXECUTABLE, "export", mcap, "--topic", topic, "--csv"}));
    ASSERT_GT(t.size(), 50u);
    const std::size_t src = column(t[0], "header.source");
    for (std::size_t i = 1; i < t.size(); ++i) ASSERT_EQ(t[i][src], "SOURCE_REAL") << "row " << i;
  }
  const auto state = csv(run_ok({DEVRE_EXECUTABLE, "export", mcap, "--topic", std::string(topics::kSimState.info.name), "--csv"}));
  ASSERT_GT(state.size(), 1000u);
  const std::size_t id = column(state[0], "header.source_id");
  for (std::size_t i = 1; i < state.size(); ++i) ASSERT_EQ(state[i][id], "emulator") << "row " << i;
}

// The emulator in this process, stepped in real time on a thread of its own.
class EmulatorThread {
 public:
  explicit EmulatorThread(const Scenario& scenario) : emulator_(emulator_options(scenario)) {
    thread_ = std::thread([this] {
      auto last = steady::now();
      while (!stop_) {
        std::this_thread::sleep_for(10ms);
        const auto now = steady::now();
        std::lock_guard<std::mutex> lock(mutex_);
        emulator_.advance(std::min(0.25, std::chrono::duration<double>(now - last).count()));
        last = now;
      }
    });
  }
  ~EmulatorThread() {
    stop_ = true;
    thread_.join();
  }
  template <typename F>
  auto with(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(emulator_);
  }

 private:
  hardware::Emulator emulator_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(RealMode, ACablePulledIsReportedWithinASecondAndTheWatchdogStopsThePropellers) {
  std::filesystem::remove_all(kOut);
  const auto scenario = Scenario::load(kScenario, builtin_registry());
  EmulatorThread emulator(*scenario);
  Participant bus(domain(), "test");
  auto health = bus.reader(topics::kHealth, 1024);
  auto compass = bus.reader(topics::kCompass, 1024);
  test::Process run({DEVRE_EXECUTABLE, "run", kScenario, "--domain", test::domain(), "--duration", "60"});

  auto compass1_real = [&] {
    for (const auto& s : compass.take()) {
      if (s.header().source_id() == "compass1" && s.header().source() == common::SOURCE_REAL) return true;
    }
    return false;
  };
  ASSERT_TRUE(test::eventually(compass1_real, 20s)) << run.err();
  // Running: the board gets frames and the vertical propellers hold the vehicle at 1 m.
  ASSERT_TRUE(test::eventually(
      [&] {
        return emulator.with([](hardware::Emulator& e) {
          double sum = 0;
          for (double w : e.applied_radps()) sum += std::abs(w);
          return !e.stats().watchdog_stopped && sum > 1.0;
        });
      },
      20s));

  health.take();
  const auto pulled = steady::now();
  emulator.with([](hardware::Emulator& e) {
    e.unplug("compass1");
    return 0;
  });
  std::optional<steady::time_point> reported;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (const auto& h : health.take()) {
          if (h.header().source_id() != "compass1" || h.links().empty()) continue;
          if (!h.links()[0].connected() && h.state() == system::STATE_FAULT) {
            reported = steady::now();
            EXPECT_NE(h.last_error().find("compass1"), std::string::npos) << h.last_error();
          }
        }
        return reported.has_value();
      },
      5s));
  EXPECT_LT(*reported - pulled, 1s) << "the loss is reported within a second";
  std::cout << "measured: cable pulled -> FAULT heartbeat in "
            << std::chrono::duration<double, std::milli>(*reported - pulled).count() << " ms\n";

  std::this_thread::sleep_for(2s);
  emulator.with([](hardware::Emulator& e) {
    e.replug("compass1");
    return 0;
  });
  compass.take();
  ASSERT_TRUE(test::eventually(compass1_real, 5s)) << "compass1 samples again after the cable is back";
  bool recovered = false;
  ASSERT_TRUE(test::eventually(
      [&] {
        for (const auto& h : health.take()) {
          if (h.header().source_id() != "compass1" || h.links().empty()) continue;
          recovered = h.links()[0].connected() && h.state() == system::STATE_ACTIVE && h.links()[0].disconnects() == 1;
        }
        return recovered;
      },
      5s));

  // The frames stop: the board's own watchdog (watchdog_s 0.3 s) stops the propellers.
  run.signal(SIGKILL);
  ASSERT_TRUE(run.wait(5s));
  const auto killed = steady::now();
  ASSERT_TRUE(test::eventually([&] { return emulator.with([](hardware::Emulator& e) { return e.stats().watchdog_stopped; }); },
                               3s));
  EXPECT_LT(steady::now() - killed, 600ms) << "watchdog 0.3 s, plus the emulator's 10 ms steps";
  std::cout << "measured: frames stopped -> watchdog in "
            << std::chrono::duration<double, std::milli>(steady::now() - killed).count() << " ms\n";
  ASSERT_TRUE(test::eventually(
      [&] {
        return emulator.with([](hardware::Emulator& e) {
          for (double w : e.applied_radps()) {
            if (w != 0.0) return false;
          }
          return true;
        });
      },
      5s))
      << "the propellers slew down to zero";
  EXPECT_EQ(emulator.with([](hardware::Emulator& e) { return e.stats().watchdog_trips; }), 1u);
}

double wrap180(double deg) {
  deg = std::fmod(deg + 180.0, 360.0);
  if (deg < 0) deg += 360.0;
  return deg - 180.0;
}

TEST(RealMode, OneSensorSwappedToItsVirtualTwinAndBackKeepsNavigationSteady) {
  std::filesystem::remove_all(kOut);
  test::Process emulator({DEVRE_EXECUTABLE, "emulate", kScenario, "--domain", test::domain()});
  ASSERT_TRUE(test::eventually(ports_open, 10s)) << emulator.err();
  Participant bus(domain(), "test");
  auto compass = bus.reader(topics::kCompass, 4096);
  auto nav = bus.reader(topics::kNavState, 4096);
  auto truth = bus.reader(topics::kSimState, 8192);
  test::Process run({DEVRE_EXECUTABLE, "run", kScenario, "--domain", test::domain(), "--duration", "45"});

  std::vector<sensors::Heading> c1;
  std::vector<nav::NavState> navs;
  std::vector<sim::State> states;
  auto drain = [&] {
    for (auto& s : compass.take()) {
      if (s.header().source_id() == "compass1") c1.push_back(s);
    }
    for (auto& s : nav.take()) navs.push_back(s);
    for (auto& s : truth.take()) states.push_back(s);
  };
  auto drain_for = [&](std::chrono::milliseconds d) {
    const auto end = steady::now() + d;
    while (steady::now() < end) {
      drain();
      std::this_thread::sleep_for(20ms);
    }
  };
  ASSERT_TRUE(test::eventually([&] {
    drain();
    return c1.size() > 50;
  }, 30s)) << run.err();
  drain_for(5s);
  auto source = [&](const char* mode) {
    // `devre source` takes a moment to discover the bus: drain meanwhile, the readers are bounded.
    std::thread t([&] { run_ok({DEVRE_EXECUTABLE, "source", "compass1", mode, "--domain", test::domain()}); });
    drain_for(8s);
    t.join();
  };
  source("virtual");
  source("real");
  drain_for(2s);
  run.signal(SIGINT);
  ASSERT_TRUE(run.wait(20s));
  drain();
  emulator.signal(SIGTERM);
  ASSERT_TRUE(emulator.wait(10s));

  // compass1: real, then virtual, then real again; no gap longer than one period (10 Hz) plus the
  // scheduling slack of a loaded machine (50 ms) across a swap.
  std::sort(c1.begin(), c1.end(), [](const auto& a, const auto& b) { return a.header().stamp_ns() < b.header().stamp_ns(); });
  std::vector<std::pair<common::Source, std::size_t>> runs;
  std::vector<std::size_t> swaps;
  for (std::size_t i = 0; i < c1.size(); ++i) {
    if (runs.empty() || runs.back().first != c1[i].header().source()) {
      if (!runs.empty()) swaps.push_back(i);
      runs.push_back({c1[i].header().source(), 0});
    }
    ++runs.back().second;
  }
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].first, common::SOURCE_REAL);
  EXPECT_EQ(runs[1].first, common::SOURCE_VIRTUAL);
  EXPECT_EQ(runs[2].first, common::SOURCE_REAL);
  EXPECT_GT(runs[1].second, 50u);
  for (const std::size_t i : swaps) {
    const double gap = (c1[i].header().stamp_ns() - c1[i - 1].header().stamp_ns()) / 1e9;
    EXPECT_LE(gap, 0.15) << "gap at the swap to " << c1[i].header().source();
    std::cout << "measured: gap at the swap to " << (c1[i].header().source() == common::SOURCE_REAL ? "real" : "virtual")
              << ": " << gap * 1000 << " ms\n";
  }
  // Navigation's heading against the emulator's truth around each swap (+-3 s): within three
  // standard deviations of compass 1's noise (Table 1), as it is before the first swap.
  ASSERT_GT(states.size(), 500u);
  std::sort(states.begin(), states.end(), [](const auto& a, const auto& b) { return a.header().stamp_ns() < b.header().stamp_ns(); });
  auto true_heading = [&](std::int64_t stamp) {
    auto it = std::lower_bound(states.begin(), states.end(), stamp,
                               [](const sim::State& s, std::int64_t t) { return s.header().stamp_ns() < t; });
    if (it == states.end()) --it;
    return it->orientation().yaw_rad() * 180.0 / M_PI;
  };
  const double bound = 3.0 * table1::kCompass1.sigma;
  for (const std::size_t i : swaps) {
    const std::int64_t at = c1[i].header().stamp_ns();
    double worst = 0;
    int n = 0;
    for (const auto& s : navs) {
      if (std::abs(s.header().stamp_ns() - at) > 3'000'000'000) continue;
      worst = std::max(worst, std::abs(wrap180(s.heading_deg() - true_heading(s.header().stamp_ns()))));
      ++n;
    }
    EXPECT_GT(n, 80) << "20 Hz for 6 s";
    EXPECT_LT(worst, bound) << "navigation's heading error around the swap to " << c1[i].header().source();
    std::cout << "measured: worst navigation heading error within 3 s of a swap: " << worst << " deg (bound " << bound
              << ")\n";
  }
}


// The fault layer sits between a device and its topic whatever the source: on the physical depth
// sensor (its driver, the emulator behind it) `devre fault depth wrong 1.5 --for 2` puts exactly
// 1.5 bar on sensors/depth, marked real, for 2 s of the run's clock, and the device's own readings
// come back after it.
TEST(RealMode, AFaultActsOnARealDeviceAsOnAVirtualOne) {
  std::filesystem::remove_all(kOut);
  test::Process emulator({DEVRE_EXECUTABLE, "emulate", kScenario, "--domain", test::domain()});
  ASSERT_TRUE(test::eventually(ports_open, 10s)) << emulator.err();
  Participant bus(domain(), "test");
  auto depth = bus.reader(topics::kDepthPressure, 4096);
  test::Process run({DEVRE_EXECUTABLE, "run", kScenario, "--domain", test::domain(), "--duration", "40"});
  std::vector<sensors::Pressure> seen;
  const auto drain = [&] {
    for (auto& s : depth.take()) seen.push_back(s);
  };
  ASSERT_TRUE(test::eventually([&] { drain(); return seen.size() > 20; }, 30s)) << run.err();
  const std::string out = run_ok({DEVRE_EXECUTABLE, "fault", "depth", "wrong", "1.5", "--for", "2", "--domain", test::domain()});
  EXPECT_NE(out.find("depth wrong value 1.5 from "), std::string::npos) << out;
  const std::size_t before = seen.size();
  ASSERT_TRUE(test::eventually([&] { drain(); return seen.size() > before && seen.back().pressure_bar() == 1.5; }, 10s));
  ASSERT_TRUE(test::eventually([&] { drain(); return seen.back().pressure_bar() != 1.5; }, 10s)) << "cleared on time";
  run.signal(SIGINT);
  ASSERT_TRUE(run.wait(20s));
  emulator.signal(SIGTERM);
  ASSERT_TRUE(emulator.wait(10s));
  std::size_t faulted = 0;
  std::int64_t first = 0, last = 0;
  for (std::size_t i = before; i < seen.size(); ++i) {
    const auto& s = seen[i];
    EXPECT_EQ(s.header().source(), common::SOURCE_REAL) << "the physical sensor's topic";
    if (s.pressure_bar() != 1.5) continue;
    if (faulted++ == 0) first = s.header().stamp_ns();
    last = s.header().stamp_ns();
  }
  // 10 Hz for 2 s: about 20 readings, spanning under the fault's 2 s.
  std::printf("measured: %zu real readings faulted over %.2f s\n", faulted, (last - first) / 1e9);
  EXPECT_GE(faulted, 15u);
  EXPECT_LE(faulted, 21u);
  EXPECT_LT(last - first, 2'000'000'000);
  EXPECT_NE(run.err().find("depth: faults now depth wrong value 1.5"), std::string::npos) << run.err();
}

}  // namespace
}  // namespace devre
