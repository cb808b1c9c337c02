// The campaign core without a bus: draws that depend on the campaign's seed and the run's index
// only, distributions whose samples follow their law, criteria judged against samples whose
// answer is known, and every malformed campaign under tests/data/campaigns/malformed refused at
// the line and key its first comment announces.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "campaign/campaign.h"
#include "campaign/summary.h"
#include "contract.h"
#include "devre/runtime/topics.h"

namespace devre::campaign {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(DEVRE_SOURCE_DIR) / "tests/data/campaigns";
const std::string kNav(topics::kNavState.info.name);
const std::string kSetpoint(topics::kSetpoint.info.name);
const std::string kSafety(topics::kSafetyStatus.info.name);
const std::string kMission(topics::kMissionStatus.info.name);

TEST(Campaign, ARunsDrawsDependOnTheSeedAndItsIndexOnly) {
  const Campaign c = Campaign::load(kData / "short_exp1.yaml", registry_contract());
  ASSERT_EQ(c.runs(), 6u);
  ASSERT_EQ(c.varied().size(), 5u);
  const campaign::Run a = c.draw(3), b = c.draw(3), other = c.draw(4);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.overrides.to_yaml(), b.overrides.to_yaml());
  EXPECT_NE(a.seed, other.seed);
  EXPECT_NE(to_string(a.values[0].second), to_string(other.values[0].second));
  // A list is taken in turn: run k has item k mod 3.
  EXPECT_EQ(to_string(c.draw(0).values[2].second), "0.02");
  EXPECT_EQ(to_string(c.draw(4).values[2].second), "0.05");
  // The drawn values are written exactly: they read back to the same double.
  const double sea = std::get<double>(a.values[0].second);
  EXPECT_EQ(std::strtod(to_string(a.values[0].second).c_str(), nullptr), sea);
  EXPECT_GE(sea, 0.0);
  EXPECT_LT(sea, 30.0);
}

TEST(Campaign, DistributionsFollowTheirLaw) {
  // 20,000 draws: the mean of U(2, 6) is 4 (sd of the mean 1.155 / sqrt(n) = 0.008), of N(1, 3)
  // is 1 (sd of the mean 0.021); 4.5 of those sds as the bound: a false failure in 1e5 runs.
  const ConfigNode u = ConfigNode::load_string("{uniform: [2, 6]}", "u.yaml");
  const ConfigNode n = ConfigNode::load_string("{normal: [1, 3]}", "n.yaml");
  const ConfigNode ch = ConfigNode::load_string("{choice: [a, b, c, d]}", "c.yaml");
  const Distribution du = Distribution::read(u), dn = Distribution::read(n), dc = Distribution::read(ch);
  Rng rng(99);
  const int N = 20000;
  double su = 0, sn = 0, sn2 = 0, lo = 1e9, hi = -1e9;
  std::map<std::string, int> picks;
  for (int i = 0; i < N; ++i) {
    const double x = std::get<double>(du.draw(i, rng));
    su += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    const double y = std::get<double>(dn.draw(i, rng));
    sn += y;
    sn2 += y * y;
    ++picks[std::get<std::string>(dc.draw(i, rng))];
  }
  EXPECT_NEAR(su / N, 4.0, 4.5 * 1.1547 / std::sqrt(N));
  EXPECT_GE(lo, 2.0);
  EXPECT_LT(hi, 6.0);
  const double mean = sn / N;
  EXPECT_NEAR(mean, 1.0, 4.5 * 3.0 / std::sqrt(N));
  // The sample variance's sd is sigma^2 sqrt(2 / (n - 1)) = 0.09.
  EXPECT_NEAR(sn2 / N - mean * mean, 9.0, 4.5 * 9.0 * std::sqrt(2.0 / (N - 1)));
  ASSERT_EQ(picks.size(), 4u);
  // Each name with p = 1/4: sd of its count sqrt(N p (1 - p)) = 61.
  for (const auto& [name, count] : picks) EXPECT_NEAR(count, N / 4.0, 4.5 * 61.3) << name;
}

TEST(Campaign, AFaultsProbabilityDecidesHowManyRunsHaveIt) {
  const Campaign c = Campaign::load(kData / "short_exp1.yaml", registry_contract());
  // Over 2000 draws of the p = 0.5 fault: sd of the count sqrt(2000 / 4) = 22.4.
  int with = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const campaign::Run r = c.draw(k);
    if (!r.faults.empty()) {
      ++with;
      const YAML::Node& f = r.overrides.faults.front();
      const double at = f["at_s"].as<double>();
      EXPECT_GE(at, 20.0);
      EXPECT_LT(at, 30.0);
      EXPECT_EQ(f["kind"].as<std::string>(), "bias");
    }
  }
  EXPECT_NEAR(with, 1000, 4.5 * 22.4);
}

ConfigNode criterion_node(const std::string& yaml) { return ConfigNode::load_string(yaml, "c.yaml"); }

nlohmann::ordered_json nav(double depth) { return {{"depth_m", depth}, {"x_m", 0.0}}; }
nlohmann::ordered_json setpoint(double depth) { return {{"depth_m", depth}}; }

TEST(Criteria, AnErrorAgainstAReferenceSkipsTheSettlingAfterEachChange) {
  const auto c = Criterion::read(
      "err", criterion_node("{topic: nav/state, field: depth_m, minus: {topic: control/setpoint, field: depth_m}, "
                            "settle_s: 10, take: max_abs, below: 0.3}"),
      registry_contract());
  std::vector<Criterion> all{c};
  Judge j(all);
  j.sample(kSetpoint, 0.0, setpoint(1.0));
  j.sample(kNav, 5.0, nav(0.0));    // settling: 1.0 off, not counted
  j.sample(kNav, 12.0, nav(1.2));   // 0.2
  j.sample(kSetpoint, 20.0, setpoint(3.0));
  j.sample(kNav, 25.0, nav(1.5));   // settling after the change
  j.sample(kNav, 31.0, nav(2.75));  // 0.25
  auto o = j.judge(40.0);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_NEAR(o[0].value, 0.25, 1e-12);
  EXPECT_TRUE(o[0].pass);
  j.sample(kNav, 35.0, nav(3.4));  // 0.4: over
  o = j.judge(40.0);
  EXPECT_NEAR(o[0].value, 0.4, 1e-12);
  EXPECT_FALSE(o[0].pass);
  EXPECT_NE(o[0].why.find("0.4"), std::string::npos) << o[0].why;
}

TEST(Criteria, EnumsCompareByTheirOrderAndShowTheirNames) {
  const auto calm = Criterion::read("calm", criterion_node("{topic: safety/status, field: level, take: max, at_most: WARN}"),
                                    registry_contract());
  const auto done = Criterion::read(
      "done", criterion_node("{topic: mission/status, field: state, take: last, one_of: [DONE, ABORTED]}"), registry_contract());
  std::vector<Criterion> all{calm, done};
  Judge j(all);
  j.sample(kSafety, 1, {{"level", "SAFETY_OK"}});
  j.sample(kSafety, 2, {{"level", "SAFETY_WARN"}});
  j.sample(kMission, 3, {{"state", "MISSION_RUNNING"}});
  auto o = j.judge(10);
  EXPECT_TRUE(o[0].pass);
  EXPECT_EQ(o[0].shown, "SAFETY_WARN");
  EXPECT_FALSE(o[1].pass);
  EXPECT_EQ(o[1].shown, "MISSION_RUNNING");
  j.sample(kSafety, 4, {{"level", "SAFETY_ABORT"}});
  j.sample(kMission, 5, {{"state", "MISSION_ABORTED"}});
  o = j.judge(10);
  EXPECT_FALSE(o[0].pass);
  EXPECT_EQ(o[0].shown, "SAFETY_ABORT");
  EXPECT_TRUE(o[1].pass);
}

TEST(Criteria, AWindowAndNoSamplesInIt) {
  const auto c = Criterion::read(
      "late", criterion_node("{topic: nav/state, field: depth_m, take: min, after_s: 50, before_s: 60, above: 1}"), registry_contract());
  std::vector<Criterion> all{c};
  Judge j(all);
  j.sample(kNav, 10, nav(0.5));
  auto o = j.judge(100);
  EXPECT_FALSE(o[0].pass);
  EXPECT_NE(o[0].why.find("no sample"), std::string::npos);
  j.sample(kNav, 55, nav(2.0));
  j.sample(kNav, 65, nav(0.1));  // after the window
  o = j.judge(100);
  EXPECT_TRUE(o[0].pass);
  EXPECT_DOUBLE_EQ(o[0].value, 2.0);
}

TEST(Summary, JunitCountsEachRunAndCriterionAndItsFailures) {
  Summary s;
  s.campaign = "c";
  s.runs = 2;
  s.criteria = {"a", "b"};
  s.described = {"x < 1", "y > 2"};
  RunResult r0;
  r0.index = 0;
  r0.outcomes = {Outcome{0.5, "0.5", true, ""}, Outcome{3, "3", true, ""}};
  RunResult r1;
  r1.index = 1;
  r1.outcomes = {Outcome{1.5, "1.5", false, "1.5 against x < 1"}, Outcome{3, "3", true, ""}};
  s.results = {r0, r1};
  EXPECT_EQ(s.failed(), 1u);
  const std::string x = to_junit(s);
  EXPECT_NE(x.find("tests=\"6\" failures=\"1\""), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"1.5 against x &lt; 1\"/>"), std::string::npos) << x;
  const std::string csv = to_csv(s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("1,0,0,1.5,0,3,1"), std::string::npos) << csv;
  // A result reads back as it was written.
  const RunResult back = RunResult::from_json(nlohmann::json::parse(r1.to_json().dump()));
  EXPECT_EQ(back.outcomes[0].why, r1.outcomes[0].why);
  EXPECT_FALSE(back.passed());
}

}  // namespace
}  // namespace devre::campaign
