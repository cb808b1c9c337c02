// End to end: the paper's experiment 1 run by the devre executable with every component its own
// participant, in lockstep (tests of behaviour run on the scenario clock, as fast as the machine
// allows).
// - Shortened (1, 3, 4 m for 50 s each): each depth is reached within 0.2 m and held: after the
//   settling bound derived in lowlevel_control_test (40 s) the navigation depth stays within 0.2 m
//   of the set point to the end of the segment, and the raw sensor's mean over that window is
//   within 0.2 m as well. (Seen: the last excursion beyond 0.2 m came 8 to 22 s after a step;
//   sensor noise keeps the lightly damped PI loop moving.)
// - Deterministic: two runs of scenarios/virtual_depth.yaml give byte-identical depth.csv, and so
//   does a third under a parallel CPU load, and so do the paper's three sites as three processes.
// - A site that dies mid-run: the master names it and every site exits with an error.

#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "eventually.h"
#include "data_steps.h"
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

// Runs the shortened experiment (with `more` arguments) and checks each depth is reached and held.
void reaches_and_holds_each_depth(const std::vector<std::string>& more) {
  const auto out = std::filesystem::current_path() / "out/virtual_depth_short";
  std::filesystem::remove_all(out);
  std::vector<std::string> argv{DEVRE_EXECUTABLE, "run",
                                std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/virtual_depth_short.yaml", "--domain",
                                test::domain(), "--clock", "lockstep"};
  argv.insert(argv.end(), more.begin(), more.end());
  const auto r = test::run(argv, std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out / "depth.png"));
  std::ifstream png(out / "depth.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const auto rows = read_csv(out / "depth.csv");
  ASSERT_GT(rows.size(), 1400u) << "10 Hz for 150 s";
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

TEST(Experiment1, ReachesAndHoldsEachDepth) { reaches_and_holds_each_depth({}); }

// The reaction chain stepping on its data (navigation on each sensor sample, the low level on each
// estimate, the propellers on each command) keeps the experiment's figures.
TEST(Experiment1, ReachesAndHoldsEachDepthWithDataTriggeredSteps) {
  reaches_and_holds_each_depth({"--overrides", test::data_steps_overrides().string()});
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One lockstep run of scenarios/virtual_depth.yaml (160 s); returns its depth.csv.
std::string run_virtual_depth() {
  const auto out = std::filesystem::current_path() / "out/virtual_depth";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/scenarios/virtual_depth.yaml",
                            "--domain", test::domain(), "--clock", "lockstep", "--speed", "max"},
                           std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // The safety supervisor watched the experiment, and none of its rules tripped.
  EXPECT_NE(r.err.find("safety: watching max_depth (EMERGENCY), nav_stale (EMERGENCY)"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" tripped ("), std::string::npos) << r.err;
  return slurp(out / "depth.csv");
}

TEST(Experiment1, LockstepRunsAreByteIdenticalEvenUnderLoad) {
  const std::string first = run_virtual_depth();
  ASSERT_GT(first.size(), 20000u) << "1600 rows";
  EXPECT_EQ(run_virtual_depth(), first) << "second run";
  // A third while two busy processes compete for both cores.
  std::vector<std::unique_ptr<test::Process>> load;
  for (int i = 0; i < 2; ++i) {
    load.push_back(std::make_unique<test::Process>(std::vector<std::string>{"/bin/sh", "-c", "while :; do :; done"}));
  }
  const std::string third = run_virtual_depth();
  for (auto& p : load) p->signal(SIGKILL);
  EXPECT_EQ(third, first) << "under load";
}

// A scenario with an empty faults: section is the scenario without one: the same depth.csv, byte
// for byte (the fault layer passes every reading through untouched).
TEST(Experiment1, AnEmptyFaultsSectionChangesNothing) {
  const std::string plain = run_virtual_depth();
  const auto dir = std::filesystem::current_path() / "out/empty_faults";
  std::filesystem::create_directories(dir);
  std::string text = slurp(std::string(DEVRE_SOURCE_DIR) + "/scenarios/virtual_depth.yaml");
  const std::string vehicle = "vehicle: vehicles/garbi.yaml";
  ASSERT_NE(text.find(vehicle), std::string::npos);
  text.replace(text.find(vehicle), vehicle.size(), "vehicle: " + std::string(DEVRE_SOURCE_DIR) + "/scenarios/vehicles/garbi.yaml");
  std::ofstream(dir / "virtual_depth_faults.yaml") << text << "\nfaults: []\n";
  const auto out = std::filesystem::current_path() / "out/virtual_depth";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", (dir / "virtual_depth_faults.yaml").string(), "--domain", test::domain(),
                            "--clock", "lockstep", "--speed", "max"},
                           std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(out / "depth.csv"), plain);
}

// The console, onboard and simulator sites of `scenario`, each a `devre node` process in lockstep,
// run to their end (each exits 0); empty when one did not end within 120 s.
std::vector<std::unique_ptr<test::Process>> run_three_sites(const std::string& scenario) {
  std::vector<std::unique_ptr<test::Process>> sites;
  for (const char* site : {"console", "onboard", "simulator"}) {
    sites.push_back(std::make_unique<test::Process>(std::vector<std::string>{
        DEVRE_EXECUTABLE, "node", "--scenario", scenario, "--site", site, "--domain", test::domain(), "--clock",
        "lockstep"}));
  }
  for (auto& p : sites) {
    if (!p->wait(std::chrono::seconds(120))) {
      ADD_FAILURE() << "a site did not end";
      return {};
    }
    EXPECT_EQ(p->exit_code(), 0) << p->err();
  }
  return sites;
}

// The same control loop spread over the paper's three sites (scenarios/lab_depth.yaml), each a
// separate `devre node` process in lockstep: the onboard site's controller drives the simulator
// site's vehicle, and the console site records it. Over 160 s of scenario time the console's
// depth.csv is byte-identical to the one-process run of virtual_depth (same seed, same
// components, same samples at the same scenario times).
TEST(Experiment1, ThreeSiteProcessesInLockstepGiveTheOneProcessResult) {
  const std::string single = run_virtual_depth();
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/scenarios/lab_depth.yaml";
  const auto out = std::filesystem::current_path() / "out/lab_depth";
  std::filesystem::remove_all(out);
  const auto sites = run_three_sites(scenario);
  ASSERT_EQ(sites.size(), 3u);
  EXPECT_EQ(sites[0]->err().find("dynamics (dynamics) active"), std::string::npos) << "the console hosted the simulator";
  EXPECT_NE(sites[2]->err().find("lockstep master"), std::string::npos) << "the simulator site is the master";
  const std::string lab = slurp(out / "depth.csv");
  ASSERT_GT(lab.size(), 20000u);
  EXPECT_EQ(lab, single);
  const auto rows = read_csv(out / "depth.csv");
  int n = 0;
  for (const auto& row : rows) {
    if (row.t < 20.0 || row.t >= 39.5) continue;
    EXPECT_LT(std::abs(row.nav - 1.0), 0.2) << "at " << row.t << " s";
    ++n;
  }
  EXPECT_GT(n, 100);
}

// Data-triggered steps over the three sites: a sensor sample of the simulator site drives the
// onboard site's navigation and low level and the simulator's propellers in rounds within its tick,
// each round across the processes; the depth.csv is the one-process run's, byte for byte.
TEST(Experiment1, DataTriggeredStepsOverThreeSitesGiveTheOneProcessResult) {
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/lab_depth_data.yaml";
  const auto out = std::filesystem::current_path() / "out/lab_depth_data";
  std::filesystem::remove_all(out);
  const auto one = test::run({DEVRE_EXECUTABLE, "run", scenario, "--domain", test::domain(), "--clock", "lockstep"},
                             std::chrono::seconds(60));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string single = slurp(out / "depth.csv");
  ASSERT_GT(single.size(), 10000u);
  std::filesystem::remove_all(out);
  const auto sites = run_three_sites(scenario);
  ASSERT_EQ(sites.size(), 3u);
  // The master (the simulator site) ran rounds across the sites: 600 sensor ticks in 60 s, each
  // with navigation, the low level and the propellers in rounds 1 to 3.
  const std::string master = sites[2]->err();
  const auto at = master.find("rounds of data-triggered steps");
  ASSERT_NE(at, std::string::npos) << master;
  const auto begin = master.rfind(' ', master.rfind(' ', at - 1) - 1) + 1;
  EXPECT_GE(std::stoul(master.substr(begin)), 3u * 600u) << master.substr(begin, at - begin);
  EXPECT_EQ(slurp(out / "depth.csv"), single);
}

// A site killed mid-run: the master waits `clock.timeout_s` (2 s here) for its answer, then
// stops every site, naming the one that died. Nothing hangs.
TEST(Experiment1, ASiteThatDiesIsNamedAndTheRunStops) {
  const std::string scenario = std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/lab_depth_lockstep.yaml";
  std::map<std::string, std::unique_ptr<test::Process>> sites;
  for (const char* site : {"console", "onboard", "simulator"}) {
    sites[site] = std::make_unique<test::Process>(std::vector<std::string>{
        DEVRE_EXECUTABLE, "node", "--scenario", scenario, "--site", site, "--domain", test::domain()});
  }
  // Paced at 20x real time, the 160 s run would take 8 s; kill the onboard site once the clock
  // has started (every site matched and stepping).
  ASSERT_TRUE(test::eventually([&] { return sites["simulator"]->err().find("clock starts") != std::string::npos; },
                               std::chrono::seconds(30)));
  sites["onboard"]->signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(sites["simulator"]->wait(std::chrono::seconds(20)));
  EXPECT_LT(std::chrono::steady_clock::now() - killed, std::chrono::seconds(8)) << "timeout 2 s";
  EXPECT_EQ(sites["simulator"]->exit_code(), 1);
  const std::string err = sites["simulator"]->err();
  EXPECT_NE(err.find("site onboard (navigation, lowlevel, setpoints, sources) did not finish tick"), std::string::npos) << err;
  ASSERT_TRUE(sites["console"]->wait(std::chrono::seconds(20)));
  EXPECT_EQ(sites["console"]->exit_code(), 1) << sites["console"]->err();
  EXPECT_NE(sites["console"]->err().find("onboard"), std::string::npos) << sites["console"]->err();
}

}  // namespace
}  // namespace devre
