// The reactive layer's core without DDS: the shipped rule bases against hand-computed outputs
// (Takagi-Sugeno: the output is the firing-weighted mean of the rules' constants), the
// coordinator on crafted proposals, and bad rule files as file:line:key errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "devre/runtime/config.h"
#include "reactive/behaviors.h"
#include "reactive/coordinator.h"
#include "reactive/rule_base.h"

namespace devre::reactive_core {
namespace {

const std::filesystem::path kRules = std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/rules";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double turn(RuleBase& rb, double error) { return rb.evaluate({{"heading_error_deg", error}}).outputs.at("turn_deg"); }

TEST(RuleBase, KeepHeadingTurnsByTheErrorNearAheadAndHardFarOff) {
  RuleBase rb = RuleBase::load(kRules / "keep_heading.fll", reactive_vocabulary());
  EXPECT_EQ(rb.name(), "keep_heading");
  EXPECT_EQ(rb.inputs(), std::vector<std::string>{"heading_error_deg"});
  EXPECT_EQ(rb.outputs(), std::vector<std::string>{"turn_deg"});
  // ahead (0.5) and starboard (0.5): (0.5 * 0 + 0.5 * 20) / 1 = 10.
  EXPECT_NEAR(turn(rb, 10.0), 10.0, 1e-9);
  EXPECT_NEAR(turn(rb, -10.0), -10.0, 1e-9);
  EXPECT_NEAR(turn(rb, 0.0), 0.0, 1e-9);
  // starboard (0.5) and far_starboard ((30 - 20) / 160 = 0.0625): (10 + 2.8125) / 0.5625.
  EXPECT_NEAR(turn(rb, 30.0), (0.5 * 20 + 0.0625 * 45) / 0.5625, 1e-9);
  // The edges of the universe, and beyond it (clamped): far_starboard alone.
  EXPECT_NEAR(turn(rb, 180.0), 45.0, 1e-9);
  EXPECT_NEAR(turn(rb, -180.0), -45.0, 1e-9);
  EXPECT_NEAR(turn(rb, 500.0), 45.0, 1e-9);
  // Activation: the strongest rule's degree.
  EXPECT_NEAR(rb.evaluate({{"heading_error_deg", 10.0}}).activation, 0.5, 1e-9);
  EXPECT_NEAR(rb.evaluate({{"heading_error_deg", 20.0}}).activation, 1.0, 1e-9);
}

TEST(RuleBase, KeepDepthStepsTowardsTheGoalAtMostAMetreAhead) {
  RuleBase rb = RuleBase::load(kRules / "keep_depth.fll", reactive_vocabulary());
  auto dive = [&](double e) { return rb.evaluate({{"depth_error_m", e}}).outputs.at("dive_m"); };
  EXPECT_NEAR(dive(0.5), 0.5, 1e-9);    // here 0.5, down 0.5: 0.5
  EXPECT_NEAR(dive(-0.25), -0.25, 1e-9);
  EXPECT_NEAR(dive(1.7), 1.0, 1e-9);    // down 0.3 and far_down 0.0143, both sink: 1
  EXPECT_NEAR(dive(50.0), 1.0, 1e-9);
  EXPECT_NEAR(dive(-50.0), -1.0, 1e-9);
  EXPECT_NEAR(dive(0.0), 0.0, 1e-9);
}

TEST(RuleBase, GoToPointCruisesFarSlowsNearAndStopsAtTheGoal) {
  RuleBase rb = RuleBase::load(kRules / "go_to_point.fll", reactive_vocabulary());
  auto at = [&](double bearing, double distance) {
    return rb.evaluate({{"bearing_error_deg", bearing}, {"distance_m", distance}, {"speed_goal_mps", 1.2}}).outputs;
  };
  EXPECT_NEAR(at(0, 100).at("surge_mps"), 1.2, 1e-9);   // far alone: cruise = the goal speed
  EXPECT_NEAR(at(0, 100).at("turn_deg"), 0.0, 1e-9);
  EXPECT_NEAR(at(10, 100).at("turn_deg"), 10.0, 1e-9);  // as keep_heading
  // 10 m: near (15 - 10) / 10 = 0.5 and far (10 - 5) / 10 = 0.5: (0.5 * 0.36 + 0.5 * 1.2) / 1.
  EXPECT_NEAR(at(0, 10).at("surge_mps"), 0.5 * 0.36 + 0.5 * 1.2, 1e-9);
  // 2 m: near alone ((2 - 0.5) / 4.5): slow. 1 m: at (1.5 - 1) / 1.5 = 1/3, near 0.5 / 4.5.
  EXPECT_NEAR(at(0, 2).at("surge_mps"), 0.36, 1e-9);
  EXPECT_NEAR(at(0, 1).at("surge_mps"), (0.5 / 4.5) * 0.36 / (1.0 / 3.0 + 0.5 / 4.5), 1e-9);
  EXPECT_NEAR(at(0, 0).at("surge_mps"), 0.0, 1e-9);
  // Goal right behind, far: turning hard (far_starboard 1) and slow: far 1 and behind 1 (cruise, slow).
  EXPECT_NEAR(at(180, 100).at("turn_deg"), 45.0, 1e-9);
  EXPECT_NEAR(at(180, 100).at("surge_mps"), (1.2 + 0.36) / 2, 1e-9);
}

TEST(RuleBase, SurfaceRisesAMetreAtATimeAndStops) {
  RuleBase rb = RuleBase::load(kRules / "surface.fll", reactive_vocabulary());
  auto out = [&](double depth) { return rb.evaluate({{"depth_m", depth}}).outputs; };
  EXPECT_NEAR(out(3.0).at("dive_m"), -1.0, 1e-9);                      // deep alone
  EXPECT_NEAR(out(0.5).at("dive_m"), (0.5 * -0.5 + 0.5 * -1.0) / 1.0, 1e-9);  // shallow 0.5 (-depth), deep 0.5
  EXPECT_NEAR(out(0.0).at("dive_m"), 0.0, 1e-9);                       // shallow alone: -0
  EXPECT_NEAR(out(3.0).at("surge_mps"), 0.0, 1e-9);
}

TEST(RuleBase, InputsMustBeThereAndFinite) {
  RuleBase rb = RuleBase::load(kRules / "keep_heading.fll", reactive_vocabulary());
  EXPECT_THROW(rb.evaluate({}), std::invalid_argument);
  EXPECT_THROW(rb.evaluate({{"heading_error_deg", kNaN}}), std::invalid_argument);
}

class BadRules : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("devre_rules_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ifstream in(kRules / "keep_heading.fll");
    std::stringstream s;
    s << in.rdbuf();
    good_ = s.str();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Writes `good_` with `from` replaced by `to`, loads it, and returns the error.
  ConfigError error_of(const std::string& from, const std::string& to) {
    std::string text = good_;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const auto path = dir_ / "bad.fll";
    std::ofstream(path) << text;
    try {
      RuleBase::load(path, reactive_vocabulary());
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for " << to;
    return ConfigError("", 0, 0, "", "");
  }
  int line_of(const std::string& needle) const {
    int line = 1;
    for (std::size_t i = 0; i < good_.find(needle); ++i) line += good_[i] == '\n';
    return line;
  }
  std::filesystem::path dir_;
  std::string good_;
};

TEST_F(BadRules, ARuleNamingAnUnknownVariableIsAnErrorAtItsLine) {
  // fuzzylite itself only logs this and drops the rule.
  const auto e = error_of("if heading_error_deg is ahead then", "if heading_eror_deg is ahead then");
  EXPECT_EQ(e.line(), line_of("if heading_error_deg is ahead then"));
  EXPECT_EQ(e.key(), "rule");
  EXPECT_NE(std::string(e.what()).find("heading_eror_deg"), std::string::npos) << e.what();
}

TEST_F(BadRules, AnUnknownTermIsAnErrorAtTheRule) {
  const auto e = error_of("then turn_deg is none", "then turn_deg is nothing");
  EXPECT_EQ(e.line(), line_of("then turn_deg is none"));
  EXPECT_EQ(e.key(), "rule");
}

TEST_F(BadRules, AFileThatDoesNotParseNamesTheLine) {
  const auto e = error_of("term: ahead Triangle", "term: ahead Triangel");
  EXPECT_EQ(e.line(), line_of("term: ahead Triangle"));
  EXPECT_EQ(e.key(), "term");
  EXPECT_NE(std::string(e.what()).find("does not parse"), std::string::npos) << e.what();
  const auto r = error_of("range: -180.000 180.000", "range: -180.000 north");
  EXPECT_EQ(r.line(), line_of("range: -180.000 180.000"));
  EXPECT_EQ(r.key(), "range");
}

TEST_F(BadRules, VariablesOutsideTheVocabularyAreRefused) {
  const auto in = error_of("InputVariable: heading_error_deg", "InputVariable: wind_deg");
  EXPECT_EQ(in.line(), line_of("InputVariable: heading_error_deg"));
  EXPECT_EQ(in.key(), "InputVariable");
  EXPECT_NE(std::string(in.what()).find("allowed: bearing_error_deg"), std::string::npos) << in.what();
  const auto out = error_of("OutputVariable: turn_deg", "OutputVariable: rudder_deg");
  EXPECT_EQ(out.line(), line_of("OutputVariable: turn_deg"));
  EXPECT_EQ(out.key(), "OutputVariable");
}

TEST_F(BadRules, AMissingFileIsAnError) {
  EXPECT_THROW(RuleBase::load(dir_ / "none.fll", reactive_vocabulary()), ConfigError);
}

Proposal proposal(std::string name, double activation, std::map<std::string, double> out, double priority = 1.0,
                  bool dominant = false) {
  return {std::move(name), priority, dominant, activation, std::move(out)};
}

TEST(Coordinator, AgreeingBehavioursGiveTheirCommonValue) {
  const auto d = coordinate({proposal("a", 0.8, {{"turn_deg", 10.0}}), proposal("b", 0.3, {{"turn_deg", 10.0}})});
  ASSERT_EQ(d.count("turn_deg"), 1u);
  EXPECT_DOUBLE_EQ(d.at("turn_deg").value, 10.0);
  EXPECT_EQ(d.at("turn_deg").from, (std::vector<std::string>{"a", "b"}));
}

TEST(Coordinator, DisagreeingBehavioursAreWeightedByActivationTimesPriority) {
  // (0.5 * 1 * 20 + 1.0 * 3 * -10) / (0.5 + 3) = -20 / 3.5.
  const auto d = coordinate({proposal("goto", 0.5, {{"turn_deg", 20.0}, {"surge_mps", 1.0}}),
                             proposal("wall", 1.0, {{"turn_deg", -10.0}}, 3.0)});
  EXPECT_NEAR(d.at("turn_deg").value, -20.0 / 3.5, 1e-12);
  EXPECT_NEAR(d.at("turn_deg").weight, 3.5, 1e-12);
  EXPECT_DOUBLE_EQ(d.at("surge_mps").value, 1.0);  // only goto has an opinion on surge
  EXPECT_FALSE(d.at("turn_deg").dominated);
}

TEST(Coordinator, AnActiveSafetyBehaviourTakesOverItsAxesOnly) {
  const auto d = coordinate({proposal("goto", 1.0, {{"turn_deg", 20.0}, {"surge_mps", 1.2}}, 5.0),
                             proposal("avoid", 0.2, {{"turn_deg", -45.0}}, 1.0, true)});
  EXPECT_DOUBLE_EQ(d.at("turn_deg").value, -45.0);
  EXPECT_TRUE(d.at("turn_deg").dominated);
  EXPECT_EQ(d.at("turn_deg").from, std::vector<std::string>{"avoid"});
  EXPECT_DOUBLE_EQ(d.at("surge_mps").value, 1.2);  // avoid says nothing about surge
  // Not firing, the safety behaviour does not count.
  const auto quiet = coordinate({proposal("goto", 1.0, {{"turn_deg", 20.0}}), proposal("avoid", 0.0, {{"turn_deg", -45.0}}, 1.0, true)});
  EXPECT_DOUBLE_EQ(quiet.at("turn_deg").value, 20.0);
}

TEST(Coordinator, AnAxisNobodyControlsIsLeftOut) {
  const auto d = coordinate({proposal("a", 1.0, {{"turn_deg", 5.0}, {"dive_m", kNaN}}), proposal("b", 0.0, {{"surge_mps", 1.0}})});
  EXPECT_EQ(d.count("turn_deg"), 1u);
  EXPECT_EQ(d.count("dive_m"), 0u);    // NaN: no rule fired for it
  EXPECT_EQ(d.count("surge_mps"), 0u); // activation 0
  EXPECT_TRUE(coordinate({}).empty());
}

BehaviorConfig goto_config() {
  BehaviorConfig c;
  c.name = "goto";
  c.kind = "go_to_point";
  c.rules = kRules / "go_to_point.fll";
  c.params = {{"x_m", 10.0}, {"y_m", 0.0}, {"speed_mps", 1.0}, {"radius_m", 1.0}};
  return c;
}

TEST(Behavior, GoToPointFeedsBearingAndDistanceFromTheNavigationEstimate) {
  Behavior b(goto_config());
  // At the origin heading north (0 deg), the goal 10 m north: straight ahead.
  auto p = b.propose(NavSample{0, 0, 3, 0, 0.5});
  EXPECT_NEAR(p.outputs.at("turn_deg"), 0.0, 1e-9);
  EXPECT_NEAR(p.outputs.at("surge_mps"), 0.5 * 0.3 + 0.5 * 1.0, 1e-9);  // 10 m: near 0.5, far 0.5
  // Heading east (90 deg): the goal is 90 deg to port.
  p = b.propose(NavSample{0, 0, 3, 90, 0.5});
  EXPECT_NEAR(p.outputs.at("turn_deg"), -45.0, 1e-9);
  // Within the radius: reached, and from then on no opinion on any axis.
  p = b.propose(NavSample{9.5, 0.2, 3, 0, 0.1});
  EXPECT_TRUE(b.reached());
  EXPECT_TRUE(coordinate({p}).empty());
  // A new goal starts it again.
  b.update(true, 1.0, {{"x_m", 50.0}});
  EXPECT_FALSE(b.reached());
  EXPECT_FALSE(coordinate({b.propose(NavSample{9.5, 0.2, 3, 0, 0.1})}).empty());
}

TEST(Behavior, AGoalReachedIsReportedOncePerGoal) {
  BehaviorConfig c;
  c.name = "depth";
  c.kind = "keep_depth";
  c.rules = kRules / "keep_depth.fll";
  c.params = {{"depth_m", 3.0}, {"tolerance_m", 0.3}};
  Behavior b(c);
  b.propose(NavSample{0, 0, 1.0, 0, 0});
  EXPECT_FALSE(b.just_reached());
  b.propose(NavSample{0, 0, 2.75, 0, 0});
  EXPECT_TRUE(b.just_reached());
  // Still holding depth (it keeps proposing), but the event does not repeat.
  EXPECT_FALSE(coordinate({b.propose(NavSample{0, 0, 2.9, 0, 0})}).empty());
  EXPECT_FALSE(b.just_reached());
  b.propose(NavSample{0, 0, 1.0, 0, 0});  // leaving the band does not re-arm it
  b.propose(NavSample{0, 0, 3.0, 0, 0});
  EXPECT_FALSE(b.just_reached());
  // A new goal does.
  b.update(true, 1.0, {{"depth_m", 5.0}});
  b.propose(NavSample{0, 0, 4.8, 0, 0});
  EXPECT_TRUE(b.just_reached());
}

TEST(Behavior, ParameterUpdatesAreChecked) {
  Behavior b(goto_config());
  EXPECT_EQ(b.check_update({{"x_m", 3.0}}), "");
  EXPECT_NE(b.check_update({{"heading_deg", 3.0}}).find("unknown parameter 'heading_deg'"), std::string::npos);
  EXPECT_NE(b.check_update({{"x_m", kNaN}}).find("not finite"), std::string::npos);
  EXPECT_NE(b.check_update({{"radius_m", 0.0}}).find("> 0"), std::string::npos);
}

TEST(Behavior, ARuleBaseNeedingAnInputTheKindDoesNotFeedIsRefused) {
  BehaviorConfig c = goto_config();
  c.kind = "keep_depth";  // feeds depth_error_m, not bearing_error_deg
  c.params = {{"depth_m", 3.0}};
  try {
    Behavior b(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'bearing_error_deg' is not fed to a keep_depth behaviour"), std::string::npos)
        << e.what();
  }
}

TEST(Behavior, TheSetPointIsTheNavigationStatePlusTheMergedChanges) {
  const std::map<std::string, Decision> d{{"turn_deg", {-20.0, 1.0, false, {"a"}}}, {"dive_m", {1.0, 1.0, false, {"b"}}}};
  const auto s = make_setpoint(d, {0, 0, 2.5, 10.0, 0});
  ASSERT_TRUE(s.heading_deg && s.depth_m);
  EXPECT_DOUBLE_EQ(*s.heading_deg, 350.0);  // across north
  EXPECT_DOUBLE_EQ(*s.depth_m, 3.5);
  EXPECT_FALSE(s.surge_mps.has_value());
  EXPECT_DOUBLE_EQ(*make_setpoint({{"dive_m", {-5.0, 1.0, false, {"b"}}}}, {0, 0, 2.0, 0, 0}).depth_m, 0.0);  // not above the surface
}

}  // namespace
}  // namespace devre::reactive_core
