// `devre batch` with real runs (workers, each a `devre run --serve` process that runs its runs one
// after another in lockstep on the test's domains, keeping their participants): a campaign gives
// the same summary with one job or two and run K alone (its worker's first run) the same outputs
// as inside it (after other runs in its worker), a criterion that cannot hold exits 1 with its failures in junit.xml, Ctrl-C leaves a
// summary of the finished runs that --merge accepts, and every malformed campaign is refused at
// the line and key its first comment announces.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "eventually.h"
#include "process.h"
#include "run_files.h"

namespace devre {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kDevre = DEVRE_EXECUTABLE;
const fs::path kData = fs::path(DEVRE_SOURCE_DIR) / "tests/data/campaigns";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("devre-batch-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

test::Result batch(std::vector<std::string> args) {
  args.insert(args.begin(), {kDevre, "batch"});
  args.insert(args.end(), {"--domain", test::domain()});
  return test::run(args, 240s);
}

// One campaign, run once with two jobs, shared by the tests below.
const fs::path& two_jobs() {
  static const fs::path dir = [] {
    const fs::path d = scratch("two-jobs");
    const auto r = batch({(kData / "short_exp1.yaml").string(), "--jobs", "2", "--out", d.string()});
    EXPECT_LE(r.exit_code, 1) << r.err;
    return d;
  }();
  return dir;
}

TEST(Batch, ACampaignJudgesEveryRunAndWritesItsSummary) {
  const fs::path& d = two_jobs();
  for (const char* f : {"summary.csv", "summary.json", "junit.xml", "report.html"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  const auto j = nlohmann::json::parse(test::read_file(d / "summary.json"));
  EXPECT_EQ(j["runs"], 6);
  EXPECT_EQ(j["finished"], 6);
  ASSERT_EQ(j["results"].size(), 6u);
  int with_fault = 0;
  for (const auto& r : j["results"]) {
    EXPECT_EQ(r["exit_code"], 0) << r.dump();
    ASSERT_EQ(r["criteria"].size(), 3u);
    // ran_to_end: each run went its 45 s (the campaign's duration_s) on the scenario clock.
    EXPECT_GE(r["criteria"][2]["value"].get<double>(), 44.0);
    EXPECT_LT(r["criteria"][2]["value"].get<double>(), 46.0);
    // The plateau error is a real figure of the run: positive, and under the bound of 1.5 m.
    const double err = r["criteria"][0]["value"].get<double>();
    EXPECT_GT(err, 0.0);
    EXPECT_LT(err, 1.5) << r.dump();
    with_fault += r["faults"].empty() ? 0 : 1;
    // Each run keeps its scenario as run and its outputs.
    const fs::path run = d / "runs" / std::to_string(r["run"].get<int>());
    EXPECT_TRUE(fs::exists(run / "overrides.yaml"));
    EXPECT_TRUE(fs::exists(run / "out/virtual_depth/depth.csv"));
    EXPECT_FALSE(fs::exists(run / "run.mcap")) << "--record none keeps no recording";
  }
  EXPECT_GT(with_fault, 0);  // p = 0.5 over six runs: the seed's draw has some
  EXPECT_LT(with_fault, 6);
  const std::string csv = test::read_file(d / "summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_NE(test::read_file(d / "report.html").find("<svg"), std::string::npos);
}

TEST(Batch, OneJobOrTwoGiveTheSameSummary) {
  const fs::path one = scratch("one-job");
  const auto r = batch({(kData / "short_exp1.yaml").string(), "--jobs", "1", "--out", one.string()});
  ASSERT_LE(r.exit_code, 1) << r.err;
  EXPECT_EQ(test::read_file(one / "summary.csv"), test::read_file(two_jobs() / "summary.csv"));
  EXPECT_EQ(test::read_file(one / "summary.json"), test::read_file(two_jobs() / "summary.json"));
}

TEST(Batch, RunKAloneIsRunKInsideTheCampaign) {
  const fs::path alone = scratch("alone");
  const auto r = batch({(kData / "short_exp1.yaml").string(), "--only", "4", "--out", alone.string()});
  ASSERT_LE(r.exit_code, 1) << r.err;
  const fs::path a = alone / "runs/4", b = two_jobs() / "runs/4";
  // Inside the campaign run 4 came after others in its worker, on the participants they left;
  // alone it was its worker's first.
  const std::regex served("run ([0-9]+) of this worker, ([0-9]+) participants kept");
  std::smatch m;
  const std::string log_b = test::read_file(b / "run.log"), log_a = test::read_file(a / "run.log");
  ASSERT_TRUE(std::regex_search(log_b, m, served)) << log_b.substr(0, 500);
  EXPECT_GT(std::stoi(m[1]), 1);
  EXPECT_GE(std::stoi(m[2]), 15) << "the runs before left their participants";
  ASSERT_TRUE(std::regex_search(log_a, m, served));
  EXPECT_EQ(std::stoi(m[1]), 1);
  EXPECT_EQ(std::stoi(m[2]), 0);
  // The run's scenario as run: the same values (its first lines name the directory it ran in).
  auto values = [](const fs::path& p) { return std::regex_replace(test::read_file(p), std::regex("^#.*\n", std::regex::multiline), ""); };
  EXPECT_EQ(values(a / "overrides.yaml"), values(b / "overrides.yaml"));
  EXPECT_NE(values(a / "overrides.yaml").find("seed: "), std::string::npos);
  for (const char* f : {"out/virtual_depth/depth.csv", "out/virtual_depth/experiment1.mcap"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(test::read_file(a / f), test::read_file(b / f)) << f << " differs";
  }
  auto ra = nlohmann::json::parse(test::read_file(a / "result.json")), rb = nlohmann::json::parse(test::read_file(b / "result.json"));
  ra.erase("wall_s");
  rb.erase("wall_s");
  EXPECT_EQ(ra, rb);
  // Only that run is in the directory.
  EXPECT_EQ(nlohmann::json::parse(test::read_file(alone / "summary.json"))["finished"], 1);
}

TEST(Batch, AWorkerAnswersEachRunAndRefusesADirectoryThatIsNotThere) {
  const fs::path d = scratch("worker");
  fs::create_directories(d / "a");
  const std::string scenario = (fs::path(DEVRE_SOURCE_DIR) / "scenarios/virtual_depth.yaml").string();
  const std::string cmd = "printf '" + (d / "a").string() + "\\n" + (d / "missing").string() + "\\n' | " + kDevre +
                          " run " + scenario + " --serve --clock lockstep --duration 1 --domain " + test::domain();
  const auto r = test::run({"/bin/sh", "-c", cmd}, 60s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "0\n") << "one answer: the first run's exit code";
  EXPECT_NE(r.err.find((d / "missing").string() + ": No such file or directory"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "a/out/virtual_depth/depth.csv"));
  EXPECT_NE(test::read_file(d / "a/run.log").find("duration reached"), std::string::npos);
}

TEST(Batch, ACriterionThatCannotHoldExitsOneWithItsFailuresInJunit) {
  const fs::path d = scratch("impossible");
  const auto r = batch({(kData / "impossible.yaml").string(), "--out", d.string(), "--record", "failed"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string junit = test::read_file(d / "junit.xml");
  EXPECT_NE(junit.find("tests=\"6\" failures=\"2\""), std::string::npos) << junit;
  const std::regex failure(R"(name="exact_depth" time="0"><failure message="[0-9.e-]+ against max_abs\(nav/state\.depth_m - control/setpoint\.depth_m\) &lt; 1e-06)");
  EXPECT_TRUE(std::regex_search(junit, failure)) << junit;
  // A failed run keeps its recording of every topic (--record failed), for a look at what happened.
  EXPECT_TRUE(fs::exists(d / "runs/0/run.mcap"));
  EXPECT_NE(test::read_file(d / "report.html").find("--only 1"), std::string::npos) << "the command that re-runs a failure";
}

TEST(Batch, CtrlCLeavesASummaryOfTheFinishedRunsThatMergeAccepts) {
  const fs::path d = scratch("stopped");
  // 500 runs: Ctrl-C comes long before the end, however fast the machine. As from a terminal: to
  // the campaign's whole process group (setsid makes it one of its own); the runs, in groups of
  // their own, are stopped by the campaign, and every result it keeps is of a run that ended.
  test::Process p({"/usr/bin/setsid", kDevre, "batch", (kData / "long_campaign.yaml").string(), "--jobs", "2", "--out",
                   d.string(), "--domain", test::domain()});
  ASSERT_TRUE(test::eventually([&] { return fs::exists(d / "runs/2/result.json"); }, 120s)) << p.err();
  ::kill(-p.pid(), SIGINT);
  ASSERT_TRUE(p.wait(30s));
  EXPECT_EQ(p.exit_code(), 1) << p.err();
  const auto j = nlohmann::json::parse(test::read_file(d / "summary.json"));
  const int finished = j["finished"].get<int>();
  EXPECT_GE(finished, 2);
  EXPECT_LT(finished, 500);
  EXPECT_NE(p.err().find("stopped after"), std::string::npos) << p.err();
  // Every run kept ran its 45 s: none cut short by the signal is a result.
  for (const auto& r : j["results"]) EXPECT_TRUE(r["criteria"][2]["pass"].get<bool>()) << r.dump();
  const auto m = test::run({kDevre, "batch", (kData / "long_campaign.yaml").string(), "--merge", d.string()});
  EXPECT_EQ(m.exit_code, 1) << m.err;  // not every run has run
  EXPECT_EQ(nlohmann::json::parse(test::read_file(d / "summary.json"))["finished"], finished);
  // The runs that finished have their results; the interrupted ones left none.
  int results = 0;
  for (const auto& e : fs::directory_iterator(d / "runs")) results += fs::exists(e.path() / "result.json") ? 1 : 0;
  EXPECT_EQ(results, finished);
}

TEST(Batch, CheckDrawsEveryRunAndRunsNone) {
  const fs::path d = scratch("checked");
  const auto r = batch({(kData / "short_exp1.yaml").string(), "--check", "--out", d.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6 runs of virtual_depth.yaml checked as drawn, 5 values varied, 1 fault, 3 criteria"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("plateau_error: max_abs(nav/state.depth_m - control/setpoint.depth_m) < 1.5"), std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(d)) << "--check runs nothing";
  // A drawn value the scenario refuses is bad input for --check too.
  const auto bad = batch({(kData / "malformed/refused_draw.yaml").string(), "--check"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

TEST(Batch, MalformedCampaignsNameTheFileLineAndKey) {
  int cases = 0;
  for (const auto& e : fs::directory_iterator(kData / "malformed")) {
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    std::smatch m;
    ASSERT_TRUE(std::regex_match(first, m, std::regex(R"(# expect: (\d+) (\S+))"))) << e.path();
    SCOPED_TRACE(e.path().filename().string());
    ++cases;
    const auto r = batch({e.path().string(), "--out", scratch("malformed").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    std::smatch em;
    ASSERT_TRUE(std::regex_search(r.err, em, std::regex(R"(^(\S+):(\d+):(\d+): (\S+): )"))) << r.err;
    EXPECT_EQ(fs::path(em[1].str()).filename(), e.path().filename()) << r.err;
    EXPECT_EQ(em[2].str(), m[1].str()) << r.err;
    EXPECT_EQ(em[4].str(), m[2].str()) << r.err;
  }
  EXPECT_GE(cases, 12);
}

}  // namespace
}  // namespace devre
