// The paper's experiment 2 in virtual mode, end to end and in lockstep (scenarios/virtual_dock.yaml
// with scenarios/missions/dock.yaml): every process and participant real, the plan run by the
// execution layer over the reactive layer. Checked from the run's files: the tasks end done, in
// order; the true track passes every waypoint within 1.5 m, in order; it never comes closer to the
// pier than the mission's avoidance distance (2 m); and the local map the mapper built from the
// sonar matches the pier's true walls where the sonar swept them.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <sstream>
#include <vector>

#include "devre/image/png.h"
#include "devre/runtime/topics.h"
#include "data_steps.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

// Distance from (x, y) to the pier's outline (x 39..44, y 12..31 in worlds/dock.yaml), from
// outside or inside.
double to_pier_walls(double x, double y) {
  const double dx = std::max({39.0 - x, 0.0, x - 44.0}), dy = std::max({12.0 - y, 0.0, y - 31.0});
  if (dx > 0 || dy > 0) return std::hypot(dx, dy);
  return std::min({x - 39.0, 44.0 - x, y - 12.0, 31.0 - y});
}

// Runs the dock mission (with `more` arguments) and checks its waypoints, standoff, map and figure.
void dock_mission_passes_its_waypoints(const std::vector<std::string>& more) {
  const auto out = std::filesystem::current_path() / "out/virtual_dock";
  std::filesystem::remove_all(out);
  std::vector<std::string> argv{DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/virtual_dock.yaml",
                                "--domain", test::domain(), "--clock", "lockstep"};
  argv.insert(argv.end(), more.begin(), more.end());
  const auto r = test::run(argv, std::chrono::seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // The sonar's multipath glitches are on (scenario: one reading in 20) and both readers of the
  // sonar held them back: what follows holds with them.
  // The number in the log just before `text` ("sonar: 4400 echoes, 212 with a multipath glitch").
  const auto number_before = [&](const std::string& text) -> long long {
    const auto end = r.err.find(text);
    if (end == std::string::npos || end == 0) return -1;
    auto start = end;
    while (start > 0 && std::isdigit(static_cast<unsigned char>(r.err[start - 1]))) --start;
    return start == end ? -1 : std::stoll(r.err.substr(start, end - start));
  };
  const long long glitches = number_before(" with a multipath glitch");
  const auto number_after = [&](const std::string& text) -> long long {
    const auto at = r.err.find(text);
    return at == std::string::npos ? -1 : std::stoll(r.err.substr(at + text.size()));
  };
  const long long mapper_held = number_after("mapper: held back ");
  const long long reactive_held = number_after("reactive: held back ");
  std::printf("sonar glitches %lld; held back by the mapper %lld, by the reactive layer %lld\n", glitches,
              mapper_held, reactive_held);
  EXPECT_GT(glitches, 100);  // ~110 s x 10 Hz x 4 transducers x 0.05 echoes
  EXPECT_GT(mapper_held, glitches / 4);
  EXPECT_GT(reactive_held, 0);

  // The safety supervisor watched, and none of its rules tripped on the fault-free mission.
  EXPECT_NE(r.err.find("safety: watching max_depth (ABORT), cage (ABORT), nav_stale (ABORT)"), std::string::npos);
  EXPECT_TRUE(test::tasks_with_event(out / "events.csv", mission::EVENT_SAFETY).empty());
  EXPECT_EQ(r.err.find(" tripped ("), std::string::npos) << r.err;

  // The tasks, each done once, in the mission's order, and nothing failed.
  EXPECT_TRUE(test::tasks_with_event(out / "events.csv", mission::EVENT_TASK_FAILED).empty());
  EXPECT_EQ(test::tasks_with_event(out / "events.csv", mission::EVENT_TASK_DONE),
            (std::vector<std::string>{"approach", "dive", "along_pier", "up"}));

  // The true track: each waypoint within 1.5 m, in order.
  const auto track = test::read_numbers(out / "track.csv", 10);  // t, nav x y depth ..., true x y depth
  ASSERT_GT(track.size(), 1000u);
  const std::array<std::array<double, 3>, 4> waypoints{{{35, 10, 0}, {35, 10, 3}, {35, 33, 3}, {35, 33, 0}}};
  std::size_t next = 0, i = 0;
  double closest = 1e9;
  for (; i < track.size(); ++i) {
    const auto& row = track[i];
    if (std::isnan(row[7])) continue;
    closest = std::min(closest, to_pier_walls(row[7], row[8]));
    if (next < waypoints.size()) {
      const auto& w = waypoints[next];
      if (std::hypot(row[7] - w[0], row[8] - w[1], row[9] - w[2]) <= 1.5) {
        std::printf("waypoint %zu (%g, %g, %g) at %.1f s\n", next + 1, w[0], w[1], w[2], row[0]);
        ++next;
      }
    }
  }
  EXPECT_EQ(next, waypoints.size()) << "waypoints passed in order";
  std::printf("closest to the pier %.2f m\n", closest);
  EXPECT_GE(closest, 2.0);

  // The local map against the pier's true walls, near the pier (the shores and rocks are other
  // walls): precision, occupied cells within 0.5 m of a wall; recall, points every 0.1 m of the
  // wall the sonar swept, the south one the leg's port transducer faces (the others it sees only
  // edge-on, at the corners, which returns no echo), where the map knows a cell within 0.5 m,
  // with an occupied cell within 0.5 m.
  const auto cells = test::read_numbers(out / "local_map.csv", 3);
  ASSERT_FALSE(cells.empty());
  std::vector<std::array<double, 2>> occupied, known;
  for (const auto& c : cells) {
    if (to_pier_walls(c[0], c[1]) > 6.0) continue;
    known.push_back({c[0], c[1]});
    if (c[2] >= 65) occupied.push_back({c[0], c[1]});
  }
  std::size_t good = 0;
  for (const auto& c : occupied) good += to_pier_walls(c[0], c[1]) <= 0.5;
  const auto near = [](const std::vector<std::array<double, 2>>& set, double x, double y) {
    return std::any_of(set.begin(), set.end(), [&](const auto& c) { return std::hypot(c[0] - x, c[1] - y) <= 0.5; });
  };
  std::size_t swept = 0, found = 0;
  const auto walk = [&](double x0, double y0, double x1, double y1) {
    const int n = static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.1);
    for (int k = 0; k <= n; ++k) {
      const double x = x0 + (x1 - x0) * k / n, y = y0 + (y1 - y0) * k / n;
      if (!near(known, x, y)) continue;
      ++swept;
      found += near(occupied, x, y);
    }
  };
  walk(39, 12, 39, 31);
  ASSERT_GT(occupied.size(), 0u);
  ASSERT_GT(swept, 100u);  // at least 10 m of wall seen
  const double precision = static_cast<double>(good) / static_cast<double>(occupied.size());
  const double recall = static_cast<double>(found) / static_cast<double>(swept);
  std::printf("local map: %zu occupied cells near the pier, precision %.2f; %.1f m of wall swept, recall %.2f\n",
              occupied.size(), precision, 0.1 * static_cast<double>(swept), recall);
  EXPECT_GE(precision, 0.8);
  EXPECT_GE(recall, 0.8);

  // And the figure.
  EXPECT_GT(image::read_png(out / "fig7c.png").cols, 500);
}

TEST(Experiment2, TheDockMissionPassesItsWaypointsKeepsOffThePierAndMapsIt) { dock_mission_passes_its_waypoints({}); }

// The reaction chain stepping on its data (navigation on each sensor sample, the low level on each
// estimate, the propellers on each command) keeps the experiment's figures.
TEST(Experiment2, TheDockMissionKeepsItsFiguresWithDataTriggeredSteps) {
  dock_mission_passes_its_waypoints({"--overrides", test::data_steps_overrides().string()});
}

// The deliberative layer end to end, in lockstep (tests/data/scenarios/survey.yaml): four free
// waypoints listed in a poor order; the planner orders them at the start, the execution layer
// takes the plan at its first task boundary, and the vehicle visits them in the planned order,
// which is the shortest of the 24 (brute force here, over the same legs: open water, straight).
TEST(Experiment2, TheDeliberativeLayerOrdersTheFreeWaypointsAndTheVehicleFollows) {
  const auto out = std::filesystem::current_path() / "out/survey";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/survey.yaml",
                            "--domain", test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(120));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream events(out / "events.csv");
  std::string line, planned;
  std::getline(events, line);
  std::vector<std::string> done;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
    const int kind = std::stoi(line.substr(c1 + 1, c2 - c1 - 1));
    if (kind == mission::EVENT_TASK_DONE) done.push_back(line.substr(c2 + 1, c3 - c2 - 1));
    if (kind == mission::EVENT_REPLANNED && planned.empty()) planned = line.substr(c3 + 1);
  }
  std::printf("planned: %s\nvisited:", planned.c_str());
  std::string visited;
  for (const auto& d : done) visited += (visited.empty() ? "" : " -> ") + d;
  std::printf(" %s\n", visited.c_str());
  EXPECT_NE(planned.find("order " + visited + " "), std::string::npos) << planned;
  // The shortest order of the four, from (0, 0) (the dive) back home to (0, 0).
  const std::map<std::string, std::array<double, 2>> w{{"w1", {25, 15}}, {"w2", {5, 3}}, {"w3", {25, -3}}, {"w4", {8, 16}}};
  std::vector<std::string> ids{"w1", "w2", "w3", "w4"};
  const auto length = [&](const std::vector<std::string>& order) {
    double total = 0, x = 0, y = 0;
    for (const auto& id : order) {
      total += std::hypot(w.at(id)[0] - x, w.at(id)[1] - y);
      x = w.at(id)[0], y = w.at(id)[1];
    }
    return total + std::hypot(x, y);
  };
  double best = 1e9;
  do best = std::min(best, length(ids));
  while (std::next_permutation(ids.begin(), ids.end()));
  ASSERT_EQ(done.size(), 7u);
  const std::vector<std::string> route(done.begin() + 1, done.begin() + 5);
  std::printf("route %.1f m, shortest %.1f m, file order %.1f m\n", length(route), best, length({"w1", "w2", "w3", "w4"}));
  EXPECT_NEAR(length(route), best, 1e-9);
  EXPECT_LT(best, length({"w1", "w2", "w3", "w4"}));
  EXPECT_EQ(done.back(), "up");
}

}  // namespace
}  // namespace devre
