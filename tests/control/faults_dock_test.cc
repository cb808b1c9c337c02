// Experiment 2 with faults, end to end in lockstep (scenarios/faults_dock.yaml): a stuck compass
// that navigation leaves out (the heading goes on with the other), a silent depth sensor, and a
// leak that the safety supervisor answers with ABORT: the mission aborts to its surface behaviour
// and the vehicle comes up. Checked from the run's log, its files and the truth.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "devre/image/png.h"
#include "devre/runtime/topics.h"
#include "devre/units.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

// The events.csv rows of one kind: (t_s, detail).
std::vector<std::pair<double, std::string>> events_of(const std::filesystem::path& csv, int kind) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, std::string>> out;
  while (std::getline(in, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
    if (c3 == std::string::npos || std::stoi(line.substr(c1 + 1, c2 - c1 - 1)) != kind) continue;
    std::string detail = line.substr(c3 + 1);
    if (detail.size() >= 2 && detail.front() == '"') detail = detail.substr(1, detail.size() - 2);
    out.emplace_back(std::stod(line.substr(0, c1)), detail);
  }
  return out;
}

TEST(FaultsDock, ACompassStuckADepthSilentAndALeakThatAbortsToTheSurface) {
  const auto out = std::filesystem::current_path() / "out/faults_dock";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/faults_dock.yaml", "--domain",
                            test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(200));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Navigation left compass1 out 2 s into its stuck fault (60 s) and took it back when it read
  // anew (90 s); the depth sensor silent from 120 s for 5 s.
  EXPECT_NE(r.err.find("navigation: compass1: stuck (the same reading for 2.0 s): left out of the fusion"), std::string::npos);
  EXPECT_NE(r.err.find("navigation: compass1 back in the fusion"), std::string::npos);
  EXPECT_NE(r.err.find("navigation: depth: silent for"), std::string::npos);

  // The supervisor: WARN for each faulted sensor, then ABORT for the leak at 150 s.
  const auto trips = events_of(out / "events.csv", mission::EVENT_SAFETY);
  ASSERT_EQ(trips.size(), 3u) << r.err;
  EXPECT_NEAR(trips[0].first, 62.0, 0.2);
  EXPECT_EQ(trips[0].second.rfind("sensor_faulted: WARN: navigation left out compass1: stuck", 0), 0u) << trips[0].second;
  EXPECT_NEAR(trips[1].first, 121.0, 0.2);
  EXPECT_EQ(trips[1].second.rfind("sensor_faulted: WARN: navigation left out depth: silent", 0), 0u) << trips[1].second;
  EXPECT_NEAR(trips[2].first, 150.0, 1.1) << "the leak detector reads at 1 Hz";
  EXPECT_EQ(trips[2].second, "leak: ABORT: water in the hull");
  // The mission's report says why.
  EXPECT_NE(r.err.find("aborted at 15"), std::string::npos);
  EXPECT_NE(r.err.find("(safety: leak: water in the hull)"), std::string::npos) << "the mission's report";

  // The truth: the heading carried by compass2 while compass1 was stuck, and the vehicle at the
  // surface (its floating depth 0.45 m + 0.2 m) within 60 s of the abort.
  const auto track = test::read_numbers(out / "track.csv", 11);  // t, nav x y depth heading ..., true x y depth heading
  ASSERT_GT(track.size(), 3000u);
  double worst_heading = 0.0;
  std::optional<double> surfaced_at;
  for (const auto& row : track) {
    if (std::isnan(row[10])) continue;
    if (row[0] >= 63.0 && row[0] <= 90.0) worst_heading = std::max(worst_heading, std::abs(wrap_180_deg(row[4] - row[10])));
    if (row[0] > trips[2].first && !surfaced_at && row[9] <= 0.45 + 0.2) surfaced_at = row[0];
  }
  std::printf("heading error while compass1 was stuck: at most %.1f deg; at the surface %.1f s after the abort\n", worst_heading,
              surfaced_at ? *surfaced_at - trips[2].first : -1.0);
  EXPECT_LT(worst_heading, 10.0);
  ASSERT_TRUE(surfaced_at.has_value()) << "never came up";
  EXPECT_LT(*surfaced_at - trips[2].first, 60.0);

  // The faults as the run published them, the figure and the recording.
  std::ifstream csv(out / "faults.csv");
  std::string header, line;
  std::getline(csv, header);
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  EXPECT_EQ(rows, (std::vector<std::string>{"compass1,stuck,60,90,scenario", "depth,off,120,125,scenario", "leak,wrong,150,,scenario"}));
  EXPECT_GT(image::read_png(out / "faults.png").rows, 900);
  EXPECT_GT(std::filesystem::file_size(out / "faults_dock.mcap"), 100'000u);
}

}  // namespace
}  // namespace devre
