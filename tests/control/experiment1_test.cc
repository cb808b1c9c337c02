// End to end: the paper's experiment 1, shortened (1, 3, 4 m for 50 s each), run by the devre
// executable with every component its own participant. Each depth is reached within 0.2 m and
// held: after the settling bound derived in lowlevel_control_test (40 s) the navigation depth
// stays within 0.2 m of the set point to the end of the segment, and the raw sensor's mean over
// that window is within 0.2 m as well. (Seen: the last excursion beyond 0.2 m came 8 to 22 s
// after a step; sensor noise keeps the lightly damped PI loop moving.)

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.h"

namespace devre {
namespace {

struct Row {
  double t, sensor, setpoint, nav;
};

std::vector<Row> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,depth_sensor_m,setpoint_m,nav_depth_m");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string f[4];
    for (auto& x : f) std::getline(s, x, ',');
    if (f[2].empty() || f[3].empty()) continue;
    rows.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[3])});
  }
  return rows;
}

TEST(Experiment1, ReachesAndHoldsEachDepth) {
  const auto out = std::filesystem::current_path() / "out/virtual_depth_short";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run",
                            std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/virtual_depth_short.yaml", "--domain",
                            test::domain()},
                           std::chrono::seconds(220));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out / "depth.png"));
  std::ifstream png(out / "depth.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const auto rows = read_csv(out / "depth.csv");
  ASSERT_GT(rows.size(), 1200u) << "10 Hz for 150 s";
  struct Segment {
    double from, to, depth;
  };
  for (const Segment seg : {Segment{0, 50, 1.0}, Segment{50, 100, 3.0}, Segment{100, 150, 4.0}}) {
    SCOPED_TRACE("set point " + std::to_string(seg.depth) + " m");
    const double settle = 40.0;
    double sum = 0, worst = 0;
    int n = 0;
    for (const auto& row : rows) {
      if (row.t < seg.from + settle || row.t >= seg.to - 0.5) continue;
      EXPECT_DOUBLE_EQ(row.setpoint, seg.depth) << "at " << row.t;
      worst = std::max(worst, std::abs(row.nav - seg.depth));
      sum += row.sensor;
      ++n;
    }
    ASSERT_GT(n, 40);
    EXPECT_LT(worst, 0.2) << "navigation depth left the 0.2 m band after settling";
    EXPECT_LT(std::abs(sum / n - seg.depth), 0.2) << "mean raw reading";
  }
}

// The same control loop spread over the paper's three sites (scenarios/lab_depth.yaml), each a
// separate `devre node` process: the onboard site's controller drives the simulator site's
// vehicle, and the console site records it. After 30 s the depth holds at 1 m.
TEST(Experiment1, RunsAcrossThreeSiteProcesses) {
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/scenarios/lab_depth.yaml";
  const auto out = std::filesystem::current_path() / "out/lab_depth";
  std::filesystem::remove_all(out);
  std::vector<std::unique_ptr<test::Process>> sites;
  for (const char* site : {"simulator", "onboard", "console"}) {
    sites.push_back(std::make_unique<test::Process>(std::vector<std::string>{
        DEVRE_EXECUTABLE, "node", "--scenario", scenario, "--site", site, "--domain", test::domain(), "--duration", "30"}));
  }
  for (auto& p : sites) {
    ASSERT_TRUE(p->wait(std::chrono::seconds(60)));
    EXPECT_EQ(p->exit_code(), 0) << p->err();
  }
  EXPECT_EQ(sites[2]->err().find("dynamics (dynamics) active"), std::string::npos) << "the console hosted the simulator";
  const auto rows = read_csv(out / "depth.csv");
  ASSERT_GT(rows.size(), 200u);
  int n = 0;
  for (const auto& row : rows) {
    if (row.t < 20.0) continue;
    EXPECT_LT(std::abs(row.nav - 1.0), 0.2) << "at " << row.t << " s";
    ++n;
  }
  EXPECT_GT(n, 40);
}

}  // namespace
}  // namespace devre
