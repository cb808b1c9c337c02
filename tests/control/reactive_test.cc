// The reactive layer end to end, in lockstep (tests/data/scenarios/reactive_goto.yaml): only
// the reactive component above the low level, with keep_depth (3 m) and go_to_point (25, 15) at
// 1 m/s within 1 m. From track.csv: the navigation position ends within the radius of the goal
// and so does the true one (the vehicle coasts to rest once there; the dead reckoning's error
// over 30 m is a few decimetres), and the depth is held; from events.csv, each monitor fires
// once, at the right moment.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "eventually.h"
#include "process.h"
#include "scenario_host.h"

namespace devre {
namespace {

TEST(Reactive, GoToPointEndsWithinItsRadiusWhileKeepDepthHoldsThreeMetres) {
  const auto out = std::filesystem::current_path() / "out/reactive_goto";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/reactive_goto.yaml",
                            "--domain", test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "track.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("t_s,nav_x_m,nav_y_m,nav_depth_m", 0), 0u) << line;
  struct Row {
    double t, nav_x, nav_y, true_x, true_y, true_depth;
  };
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    if (f.size() < 10 || f[7].empty()) continue;
    rows.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[7]), std::stod(f[8]), std::stod(f[9])});
  }
  ASSERT_GT(rows.size(), 1000u);
  // The monitors: each goal's event once, within one reactive period (0.1 s) of the first
  // navigation sample that met it.
  std::ifstream events(out / "events.csv");
  std::getline(events, line);
  ASSERT_EQ(line, "t_s,kind,task_id,detail");
  std::map<int, std::vector<double>> at;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    at[std::stoi(line.substr(c1 + 1, c2 - c1 - 1))].push_back(std::stod(line.substr(0, c1)));
  }
  ASSERT_EQ(at[mission::EVENT_POSITION_REACHED].size(), 1u);
  ASSERT_EQ(at[mission::EVENT_DEPTH_REACHED].size(), 1u);
  std::ifstream track(out / "track.csv");
  std::getline(track, line);
  double first_there = -1, first_deep = -1;
  while (std::getline(track, line)) {
    std::vector<double> f;
    std::stringstream s(line);
    std::string x;
    for (int i = 0; i < 4 && std::getline(s, x, ','); ++i) f.push_back(std::stod(x));
    if (first_there < 0 && std::hypot(f[1] - 25.0, f[2] - 15.0) <= 1.0) first_there = f[0];
    if (first_deep < 0 && std::abs(f[3] - 3.0) <= 0.3) first_deep = f[0];
  }
  std::printf("position reached at %.2f s (first within 1 m at %.2f s), depth at %.2f s (%.2f s)\n",
              at[mission::EVENT_POSITION_REACHED][0], first_there, at[mission::EVENT_DEPTH_REACHED][0], first_deep);
  EXPECT_GE(at[mission::EVENT_POSITION_REACHED][0], first_there);
  EXPECT_LE(at[mission::EVENT_POSITION_REACHED][0], first_there + 0.1 + 1e-6);
  EXPECT_GE(at[mission::EVENT_DEPTH_REACHED][0], first_deep);
  EXPECT_LE(at[mission::EVENT_DEPTH_REACHED][0], first_deep + 0.1 + 1e-6);
  const Row& end = rows.back();
  const double nav_miss = std::hypot(end.nav_x - 25.0, end.nav_y - 15.0);
  const double true_miss = std::hypot(end.true_x - 25.0, end.true_y - 15.0);
  std::printf("end: navigation %.2f m, truth %.2f m from the goal\n", nav_miss, true_miss);
  EXPECT_LE(nav_miss, 1.0);
  EXPECT_LE(true_miss, 1.0);
  double worst_depth = 0;
  for (const auto& row : rows) {
    if (row.t > 20.0) worst_depth = std::max(worst_depth, std::abs(row.true_depth - 3.0));
  }
  EXPECT_LE(worst_depth, 0.3);
}

// An event handler (tests/data/scenarios/reactive_surface.yaml): once go-to-point raises
// position reached, surface (dominant) takes over and keep-depth and go-to-point stop. The
// vehicle then comes up: the set point rises a metre ahead of it at a time and the depth loop
// (at most 0.65 m/s in heave) follows, so 3 m take well under 15 s; surface raises its own
// event once.
TEST(Reactive, OnPositionReachedTheHandlerSurfacesTheVehicle) {
  const auto out = std::filesystem::current_path() / "out/reactive_surface";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/reactive_surface.yaml",
                            "--domain", test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream events(out / "events.csv");
  std::string line;
  std::getline(events, line);
  std::vector<std::pair<int, double>> seen;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    seen.emplace_back(std::stoi(line.substr(c1 + 1, c2 - c1 - 1)), std::stod(line.substr(0, c1)));
  }
  // keep_depth at 3 m, then go_to_point, then surface: three events, in that order.
  ASSERT_EQ(seen.size(), 3u) << r.err;
  EXPECT_EQ(seen[0].first, mission::EVENT_DEPTH_REACHED);
  EXPECT_EQ(seen[1].first, mission::EVENT_POSITION_REACHED);
  EXPECT_EQ(seen[2].first, mission::EVENT_DEPTH_REACHED);
  const double there = seen[1].second, surfaced = seen[2].second;
  std::printf("position reached at %.2f s, surfaced at %.2f s\n", there, surfaced);
  EXPECT_GT(surfaced, there);
  EXPECT_LT(surfaced - there, 15.0);
  // And it stays up: from the surface event on, the true depth stays below 0.3 m; above the
  // surface the model has no free surface (garbi rises on), so the bound there is the depth
  // loop's derived overshoot, 0.69 m (lowlevel_control_test).
  std::ifstream track(out / "track.csv");
  std::getline(track, line);
  double deepest = -1e9, highest = 1e9;
  while (std::getline(track, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() > 9 && !f[9].empty() && std::stod(f[0]) > surfaced) {
      deepest = std::max(deepest, std::stod(f[9]));
      highest = std::min(highest, std::stod(f[9]));
    }
  }
  EXPECT_LE(deepest, 0.3);
  EXPECT_GE(highest, -0.69);
}

// Over a real bus, in real time: the reactive component fed a navigation estimate, commanded
// over control/behaviors; bad commands are rejected and counted and change nothing.
class ReactiveNode : public test::ScenarioHostTest {
 protected:
  ReactiveNode() : ScenarioHostTest("tests/data/scenarios/reactive_node.yaml", 0.2) {}
};

control::BehaviorActivation activation(const std::string& name, bool enabled, std::vector<std::pair<std::string, double>> params = {}) {
  control::BehaviorActivation a;
  a.name(name);
  a.enabled(enabled);
  a.priority(1.0);
  for (const auto& [k, v] : params) {
    common::Parameter p;
    p.key(k);
    p.value(v);
    a.parameters().push_back(p);
  }
  return a;
}

TEST_F(ReactiveNode, CommandsSwitchBehavioursAndBadOnesChangeNothing) {
  Participant probe(domain_id(), "probe-reactive");
  auto nav = probe.writer(topics::kNavState, {common::SOURCE_VIRTUAL, "navigation"});
  auto commands = probe.writer(topics::kBehaviors, {common::SOURCE_REAL, "console"});
  auto setpoints = probe.reader(topics::kSetpoint, 256);
  auto health = probe.reader(topics::kHealth, 256);
  std::atomic<bool> stop{false};
  std::thread feeder([&] {  // at the origin, heading north, at 3 m
    while (!stop.load()) {
      nav::NavState n;
      n.depth_m(3.0);
      nav.write(n);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the stimulus: 50 Hz
    }
  });
  auto latest_setpoint = [&](auto&& pred) {
    std::optional<control::Setpoint> seen;
    return test::eventually([&] {
      for (auto& s : setpoints.take()) seen = s;
      return seen && pred(*seen);
    }, std::chrono::seconds(10));
  };
  // As configured: keep_heading 90 alone, from heading 0: a hard turn (at most 45 deg ahead of the
  // heading per set point), nothing on surge or depth.
  EXPECT_TRUE(latest_setpoint([](const auto& s) {
    return s.heading_active() && std::abs(s.heading_deg() - 45.0) < 1e-9 && !s.surge_active() && !s.depth_active();
  }));

  // go_to_point on with a new goal 10 deg to starboard, keep_heading off (not listed).
  control::BehaviorCommand c;
  c.behaviors().push_back(activation("goto", true, {{"x_m", 50.0}, {"y_m", 50.0 * std::tan(10.0 * M_PI / 180.0)}}));
  ASSERT_TRUE(test::eventually([&] { return commands.matched() > 0; }));
  commands.write(c);
  EXPECT_TRUE(latest_setpoint([](const auto& s) {
    return s.surge_active() && s.heading_active() && std::abs(s.heading_deg() - 10.0) < 1e-6;  // turn = bearing error
  }));

  // Bad commands: an unknown behaviour, an unknown parameter. Each is rejected whole.
  control::BehaviorCommand unknown;
  unknown.behaviors().push_back(activation("wall", true));
  commands.write(unknown);
  control::BehaviorCommand param;
  param.behaviors().push_back(activation("heading", true, {{"depth_m", 2.0}}));
  commands.write(param);
  std::uint64_t rejected = 0;
  EXPECT_TRUE(test::eventually([&] {
    for (const auto& h : health.take()) {
      if (h.header().source_id() == "reactive") rejected = h.rejected();
    }
    return rejected >= 2;
  }, std::chrono::seconds(10)));
  // And the configuration in force stayed: still going to the point.
  setpoints.take();
  EXPECT_TRUE(latest_setpoint([](const auto& s) { return s.surge_active(); }));
  stop = true;
  feeder.join();
}

}  // namespace
}  // namespace devre
