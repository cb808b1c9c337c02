// The paper's hybrid experiment end to end, in real time (scenarios/hybrid_dock.yaml): the
// thrusters, compasses, speed, depth and bottle sensors are physical devices behind their drivers
// (the vehicle emulator), the sonar is virtual and casts from the navigation estimate against the
// virtual dock. The emulator puts the vehicle in the water 1 m north of where navigation thinks
// it starts, so that a sonar following nav/state and one following the truth keep the wall at
// different true distances.
// - every sonar sample says SOURCE_VIRTUAL, every compass sample SOURCE_REAL;
// - the mission's tasks end done, in order; the track as sensed by the vehicle passes every
//   waypoint within 1.5 m, in order (experiment 2's criterion, on what the vehicle knows);
// - along the pier, the wall is kept at its 4 m standoff from the navigated track (the sonar
//   follows nav/state) and so 1 m closer from the true one; the local map and Fig. 7d are left.

#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <thread>

#include "devre/image/png.h"
#include "devre/runtime/bus.h"
#include "eventually.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

using namespace std::chrono_literals;

TEST(Hybrid, TheDockMissionWithRealDevicesAndAVirtualSonarCastFromNavigation) {
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/scenarios/hybrid_dock.yaml";
  const std::filesystem::path out = "out/hybrid_dock";
  std::filesystem::remove_all(out);
  std::filesystem::remove_all("out/emulator");
  test::Process emulator({DEVRE_EXECUTABLE, "emulate", scenario, "--domain", test::domain(), "--initial-position", "1,0,0"});
  ASSERT_TRUE(test::eventually([] { return std::filesystem::exists("out/emulator/thrusters"); }, 10s)) << emulator.err();
  Participant bus(std::stoi(test::domain()), "test");
  auto sonar = bus.reader(topics::kSonar, 4096);
  auto compass = bus.reader(topics::kCompass, 4096);
  test::Process run({DEVRE_EXECUTABLE, "run", scenario, "--domain", test::domain()});
  std::size_t sonar_n = 0, compass_n = 0, not_virtual = 0, not_real = 0;
  while (run.running() && !run.wait(50ms)) {
    for (const auto& s : sonar.take()) {
      ++sonar_n;
      not_virtual += s.header().source() != common::SOURCE_VIRTUAL;
    }
    for (const auto& s : compass.take()) {
      ++compass_n;
      not_real += s.header().source() != common::SOURCE_REAL;
    }
  }
  emulator.signal(SIGTERM);
  ASSERT_TRUE(emulator.wait(10s));
  ASSERT_EQ(run.exit_code(), 0) << run.err();
  EXPECT_GT(sonar_n, 1000u) << "10 Hz for 110 s";
  EXPECT_GT(compass_n, 1500u) << "two compasses at 10 Hz";
  EXPECT_EQ(not_virtual, 0u) << "sonar samples not marked virtual";
  EXPECT_EQ(not_real, 0u) << "compass samples not marked real";

  EXPECT_TRUE(test::tasks_with_event(out / "events.csv", mission::EVENT_TASK_FAILED).empty());
  EXPECT_EQ(test::tasks_with_event(out / "events.csv", mission::EVENT_TASK_DONE),
            (std::vector<std::string>{"approach", "dive", "along_pier", "up"}));

  const auto track = test::read_numbers(out / "track.csv", 10);  // t, nav x y depth ..., true x y depth
  ASSERT_GT(track.size(), 1000u);
  const std::array<std::array<double, 3>, 4> waypoints{{{35, 10, 0}, {35, 10, 3}, {35, 33, 3}, {35, 33, 0}}};
  std::size_t next = 0;
  double nav_standoff = 0, true_standoff = 0;
  int leg = 0;
  for (const auto& row : track) {
    if (next < waypoints.size() && std::hypot(row[1] - waypoints[next][0], row[2] - waypoints[next][1],
                                              row[3] - waypoints[next][2]) <= 1.5) {
      ++next;
    }
    // Along the pier's south wall (x = 39), at depth, past the turn and before the corner.
    if (row[2] > 15 && row[2] < 28 && row[3] > 2.5 && !std::isnan(row[7])) {
      nav_standoff += 39.0 - row[1];
      true_standoff += 39.0 - row[7];
      ++leg;
    }
  }
  EXPECT_EQ(next, waypoints.size()) << "waypoints passed in order by the navigated track";
  ASSERT_GT(leg, 100);
  nav_standoff /= leg;
  true_standoff /= leg;
  std::printf("along the pier: wall %.2f m from the navigated track, %.2f m from the true one\n", nav_standoff,
              true_standoff);
  EXPECT_NEAR(nav_standoff, 4.0, 0.5) << "the sonar follows nav/state";
  EXPECT_NEAR(true_standoff, 3.0, 0.5) << "the true vehicle is 1 m north of its estimate";
  EXPECT_GT(image::read_png(out / "fig7d.png").cols, 500);
  EXPECT_GT(image::read_png(out / "local_map.png").cols, 100);
}

}  // namespace
}  // namespace devre
