// A fleet end to end in lockstep (scenarios/fleet_dock.yaml): two GARBIs, each its own control
// stack, survey the pier's two long sides, report their positions acoustically to the surface
// station and meet at a rendezvous, each telling the other it is there. Checked from the run's
// log and files: both missions done, the hulls never closer than 2 m, the acoustic fixes where
// the vehicles were, and a second run the same byte for byte.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "devre/image/png.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

struct Sample {
  double x, y, z;
};
// truth.csv: per vehicle, per time [ms], the true position.
std::map<std::string, std::map<long, Sample>> read_truth(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::map<long, Sample>> out;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, v, x, y, z;
    std::getline(s, t, ',');
    std::getline(s, v, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    std::getline(s, z, ',');
    out[v][std::lround(std::stod(t) * 1000)] = {std::stod(x), std::stod(y), std::stod(z)};
  }
  return out;
}

test::Result run_fleet() {
  return test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/fleet_dock.yaml", "--domain",
                    test::domain(), "--clock", "lockstep"},
                   std::chrono::seconds(600));
}

TEST(FleetDock, TwoVehiclesSurveyReportAndMeetWithoutTouchingTheSameEveryRun) {
  const auto out = std::filesystem::current_path() / "out/fleet_dock";
  std::filesystem::remove_all(out);
  const auto r = run_fleet();
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Both missions done: each ended on the other's word.
  EXPECT_NE(r.err.find("alpha/execution: done wait_bravo"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bravo/execution: done wait_alpha"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(message from bravo: bravo at rendezvous)"), std::string::npos);
  EXPECT_NE(r.err.find("(message from alpha: alpha at rendezvous)"), std::string::npos);
  EXPECT_NE(r.err.find("contacts: alpha 0, bravo 0"), std::string::npos) << "no hull met the pier or the other hull";

  // The hulls never closer than 2 m: the centres farther apart than 2 m plus both half-diagonals
  // of GARBI's 1.3 x 0.7 x 0.9 m box (a bound that holds whatever their headings).
  const auto truth = read_truth(out / "truth.csv");
  ASSERT_EQ(truth.size(), 2u);
  const auto& a = truth.at("alpha");
  const auto& b = truth.at("bravo");
  ASSERT_GT(a.size(), 5000u);
  const double half_diagonal = 0.5 * std::sqrt(1.3 * 1.3 + 0.7 * 0.7 + 0.9 * 0.9);
  double closest = 1e9;
  std::size_t paired = 0;
  for (const auto& [t, p] : a) {
    const auto q = b.find(t);
    if (q == b.end()) continue;
    ++paired;
    closest = std::min(closest, std::hypot(p.x - q->second.x, p.y - q->second.y, p.z - q->second.z));
  }
  std::printf("closest approach of the centres: %.2f m (bound %.2f m)\n", closest, 2.0 + 2 * half_diagonal);
  ASSERT_GT(paired, 5000u) << "both vehicles' states at the same stamps";
  EXPECT_GT(closest, 2.0 + 2 * half_diagonal);
  // Both surveyed their side: alpha along x = 35, bravo along x = 50, each most of the pier's
  // length (y 12..31).
  const auto span_at = [](const std::map<long, Sample>& track, double x0) {
    double lo = 1e9, hi = -1e9;
    for (const auto& [t, p] : track) {
      if (std::abs(p.x - x0) < 1.5 && p.z > 2.0) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
    }
    return hi - lo;
  };
  EXPECT_GT(span_at(a, 35.0), 15.0);
  EXPECT_GT(span_at(b, 50.0), 15.0);

  // The acoustic fixes: from both, each within 3 m of where its vehicle truly was when it sent
  // (the report is the navigated position; the dead-reckoning error stays small over this run),
  // every 15 s but for what the channel lost.
  std::ifstream fin(out / "fixes.csv");
  std::string line;
  std::getline(fin, line);
  std::map<std::string, int> per;
  double worst = 0.0;
  while (std::getline(fin, line)) {
    std::stringstream s(line);
    std::string f[6];
    for (auto& x : f) std::getline(s, x, ',');
    const std::string v = f[1];
    ++per[v];
    const double range = std::stod(f[5]);
    const long sent_ms = std::lround((std::stod(f[0]) - range / 1500.0) * 1000);  // roughly when it was sent
    const auto& track = truth.at(v);
    const auto near = track.lower_bound(sent_ms - 250);
    ASSERT_NE(near, track.end());
    worst = std::max(worst, std::hypot(near->second.x - std::stod(f[2]), near->second.y - std::stod(f[3])));
  }
  std::printf("acoustic fixes: alpha %d, bravo %d; farthest from the truth %.2f m\n", per["alpha"], per["bravo"], worst);
  EXPECT_GE(per["alpha"], 8);
  EXPECT_GE(per["bravo"], 8);
  EXPECT_LT(worst, 3.0);

  // The figure and the recording.
  const auto png = image::read_png(out / "fleet.png");
  EXPECT_GT(png.cols, 500);
  EXPECT_TRUE(std::filesystem::exists(out / "fleet_dock.mcap"));
  EXPECT_TRUE(std::filesystem::exists(out / "alpha/local_map.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "bravo/local_map.png"));

  // Once more: the same bytes (every state of both vehicles, every fix), and the same samples on
  // the control topics of the recording.
  const std::string truth_bytes = test::read_file(out / "truth.csv"), fixes_bytes = test::read_file(out / "fixes.csv");
  std::filesystem::rename(out / "fleet_dock.mcap", out.parent_path() / "fleet_dock_first.mcap");
  const auto again = run_fleet();
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(test::read_file(out / "truth.csv"), truth_bytes);
  EXPECT_EQ(test::read_file(out / "fixes.csv"), fixes_bytes);
  const auto diff = test::run({DEVRE_EXECUTABLE, "diff", (out.parent_path() / "fleet_dock_first.mcap").string(),
                               (out / "fleet_dock.mcap").string(), "--topics",
                               "(alpha|bravo)/(nav/state|mission/status|actuators/thrusters|sensors/sonar)|comms/acoustic_rx"});
  EXPECT_EQ(diff.exit_code, 0) << diff.out << diff.err;
}

}  // namespace
}  // namespace devre
