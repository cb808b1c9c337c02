// The reactive layer's core without DDS: the shipped rule bases against hand-computed outputs
// (Takagi-Sugeno: the output is the firing-weighted mean of the rules' constants), the
// coordinator on crafted proposals, and bad rule files as file:line:key errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "devre/runtime/config.h"
#include "reactive/behaviors.h"
#include "reactive/coordinator.h"
#include "reactive/rule_base.h"
#include "reactive/monitors.h"
#include "reactive/wall_tracker.h"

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
  auto at = [&](double bearing, double distance, double depth_error = 0.0) {
    return rb.evaluate({{"bearing_error_deg", bearing}, {"distance_m", distance}, {"speed_goal_mps", 1.2},
                        {"depth_error_m", depth_error}})
        .outputs;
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
  // The goal depth as keep_depth: the error within a metre, at most a metre; the universe's edge.
  EXPECT_NEAR(at(0, 100, 0.0).at("dive_m"), 0.0, 1e-9);
  EXPECT_NEAR(at(0, 100, 0.4).at("dive_m"), 0.4, 1e-9);
  EXPECT_NEAR(at(0, 100, -3.0).at("dive_m"), -1.0, 1e-9);
  EXPECT_NEAR(at(0, 100, 80.0).at("dive_m"), 1.0, 1e-9);
}

TEST(RuleBase, SurfaceRisesAMetreAtATimeAndStops) {
  RuleBase rb = RuleBase::load(kRules / "surface.fll", reactive_vocabulary());
  auto out = [&](double depth) { return rb.evaluate({{"depth_m", depth}}).outputs; };
  EXPECT_NEAR(out(3.0).at("dive_m"), -1.0, 1e-9);                      // deep alone
  EXPECT_NEAR(out(0.5).at("dive_m"), (0.5 * -0.5 + 0.5 * -1.0) / 1.0, 1e-9);  // shallow 0.5 (-depth), deep 0.5
  EXPECT_NEAR(out(0.0).at("dive_m"), 0.0, 1e-9);                       // shallow alone: -0
  EXPECT_NEAR(out(3.0).at("surge_mps"), 0.0, 1e-9);
}

// follow_wall (written for a wall on starboard, turn > 0 towards it): Takagi-Sugeno, each turn
// consequent is a desired angle to the wall minus the present one, wall_angle_deg.
std::map<std::string, double> wall_in(double error_m, double angle_deg, double forward_m, double speed = 0.8) {
  return {{"standoff_error_m", error_m}, {"wall_angle_deg", angle_deg}, {"range_forward_m", forward_m}, {"speed_goal_mps", speed}};
}

TEST(RuleBase, FollowWallHoldsTheLineApproachesAndBacksOff) {
  auto rb = RuleBase::load(kRules / "follow_wall.fll", reactive_vocabulary());
  const auto turn = [&](double e, double a, double f = 30.0) { return rb.evaluate(wall_in(e, a, f)).outputs.at("turn_deg"); };
  // On the line (only on_line fires, desired angle 30 deg per metre of error): turn = 30 e - angle.
  EXPECT_NEAR(turn(0.0, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(turn(0.0, 10.0), -10.0, 1e-9);      // closing on the wall at 10 deg: turn away by 10
  EXPECT_NEAR(turn(1.0, 0.0), 30.0, 1e-9);        // 1 m too far: on_line 2/3, far 0
  EXPECT_NEAR(turn(-0.5, 0.0), -15.0, 1e-9);      // half a metre too close
  // 2 m too far, 5 deg towards it: on_line 1/3 (30*2 - 5 = 55), far 1/2 (30 - 5 = 25).
  EXPECT_NEAR(turn(2.0, 5.0), (55.0 / 3 + 25.0 / 2) / (1.0 / 3 + 0.5), 1e-9);
  EXPECT_NEAR(turn(-5.0, 0.0), -30.0, 1e-9);      // much too close: back off at 30 deg
  EXPECT_NEAR(turn(27.0, 0.0), 30.0, 1e-9);       // nothing on the side: approach at 30 deg
  EXPECT_NEAR(turn(500.0, 0.0), 30.0, 1e-9);      // beyond the universe: its edge holds
  EXPECT_NEAR(turn(0.0, -90.0), 60.0, 1e-9);      // the turn is bounded (lock-range) at 60 deg
  // A wall ahead (blocked from 8 m, fully at 3 m) turns away, -45, averaged with holding the line.
  EXPECT_NEAR(turn(0.0, 0.0, 3.0), -22.5, 1e-9);
  EXPECT_NEAR(turn(0.0, 0.0, 5.5), 0.5 * -45.0 / 1.5, 1e-9);
  // Surge: the goal speed when clear ahead, 0.4 of it blocked, blended between.
  EXPECT_NEAR(rb.evaluate(wall_in(0.0, 0.0, 30.0)).outputs.at("surge_mps"), 0.8, 1e-9);
  EXPECT_NEAR(rb.evaluate(wall_in(0.0, 0.0, 3.0)).outputs.at("surge_mps"), 0.32, 1e-9);
  EXPECT_NEAR(rb.evaluate(wall_in(0.0, 0.0, 5.5)).outputs.at("surge_mps"), 0.5 * 0.8 + 0.5 * 0.32, 1e-9);
}

std::map<std::string, double> avoid_in(double forward, double port, double starboard) {
  return {{"clearance_forward_m", forward}, {"clearance_port_m", port}, {"clearance_starboard_m", starboard},
          {"side_balance_m", starboard - port}};
}

TEST(RuleBase, AvoidObstacleIsQuietWhenClearAndTurnsAwayWhenNot) {
  auto rb = RuleBase::load(kRules / "avoid_obstacle.fll", reactive_vocabulary());
  auto r = rb.evaluate(avoid_in(10.0, 10.0, 10.0));  // everything 3 m beyond the distance or more
  EXPECT_EQ(r.activation, 0.0);
  EXPECT_TRUE(std::isnan(r.outputs.at("turn_deg")));
  EXPECT_TRUE(std::isnan(r.outputs.at("surge_mps")));
  // Ahead 1.5 m beyond the distance (near 0.5), the sides even: hard starboard, slow.
  r = rb.evaluate(avoid_in(1.5, 10.0, 10.0));
  EXPECT_DOUBLE_EQ(r.activation, 0.5);
  EXPECT_NEAR(r.outputs.at("turn_deg"), 45.0, 1e-9);
  EXPECT_NEAR(r.outputs.at("surge_mps"), 0.3, 1e-9);
  // At the distance ahead (near 1, inside 0.5) with 5 m more room to port: hard port, and the
  // surge between slow (1) and stop (0.5).
  r = rb.evaluate(avoid_in(0.0, 10.0, 5.0));
  EXPECT_NEAR(r.outputs.at("turn_deg"), -45.0, 1e-9);
  EXPECT_NEAR(r.outputs.at("surge_mps"), 0.3 / 1.5, 1e-9);
  // Something abeam to port within the band: a gentle turn to starboard, no opinion on surge.
  r = rb.evaluate(avoid_in(10.0, 1.5, 10.0));
  EXPECT_NEAR(r.outputs.at("turn_deg"), 20.0, 1e-9);
  EXPECT_TRUE(std::isnan(r.outputs.at("surge_mps")));
  // Ahead (0.5) and to port (1.0) together: (0.5 * 45 + 1.0 * 20) / 1.5.
  EXPECT_NEAR(rb.evaluate(avoid_in(1.5, 0.0, 10.0)).outputs.at("turn_deg"), (22.5 + 20.0) / 1.5, 1e-9);
  // Far inside the universe's edge: the edge holds.
  EXPECT_NEAR(rb.evaluate(avoid_in(-100.0, 30.0, 30.0)).outputs.at("turn_deg"), 45.0, 1e-9);
}

TEST(RuleBase, TeleopPassesTheJoystickWhileTheDeadmanIsHeld) {
  auto rb = RuleBase::load(kRules / "teleop.fll", reactive_vocabulary());
  auto r = rb.evaluate({{"deadman", 1.0}, {"joy_surge", 0.5}, {"joy_yaw", -0.5}, {"joy_heave", 0.25}});
  EXPECT_DOUBLE_EQ(r.activation, 1.0);
  EXPECT_NEAR(r.outputs.at("surge_mps"), 0.6, 1e-9);
  EXPECT_NEAR(r.outputs.at("turn_deg"), -15.0, 1e-9);
  EXPECT_NEAR(r.outputs.at("dive_m"), 0.25, 1e-9);
  EXPECT_NEAR(rb.evaluate({{"deadman", 1.0}, {"joy_surge", -1.0}, {"joy_yaw", 1.0}, {"joy_heave", -1.0}}).outputs.at("surge_mps"),
              -0.5, 1e-9);  // astern at most 0.5 m/s
  r = rb.evaluate({{"deadman", 0.0}, {"joy_surge", 1.0}, {"joy_yaw", 1.0}, {"joy_heave", 1.0}});
  EXPECT_EQ(r.activation, 0.0);  // released: no opinion on anything
  EXPECT_TRUE(std::isnan(r.outputs.at("surge_mps")) && std::isnan(r.outputs.at("turn_deg")) && std::isnan(r.outputs.at("dive_m")));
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

TEST(Behavior, GoToPointWithAGoalDepthGoesThereInThreeDimensions) {
  BehaviorConfig c = goto_config();
  Behavior flat(c);
  // Without a goal depth it leaves the depth alone.
  auto p = flat.propose(NavSample{0, 0, 1.0, 0, 0.5});
  EXPECT_TRUE(std::isnan(p.outputs.at("dive_m")));
  c.params["depth_m"] = 3.0;
  Behavior b(c);
  p = b.propose(NavSample{0, 0, 1.0, 0, 0.5});  // 2 m too shallow: sink a metre
  EXPECT_NEAR(p.outputs.at("dive_m"), 1.0, 1e-9);
  p = b.propose(NavSample{0, 0, 3.5, 0, 0.5});  // half a metre too deep: rise half a metre
  EXPECT_NEAR(p.outputs.at("dive_m"), -0.5, 1e-9);
  // Within 1 m horizontally but 2 m above the goal: not there yet.
  b.propose(NavSample{9.5, 0, 1.0, 0, 0.1});
  EXPECT_FALSE(b.reached());
  b.propose(NavSample{9.5, 0, 2.5, 0, 0.1});  // sqrt(0.5^2 + 0.5^2) = 0.71 m from it
  EXPECT_TRUE(b.reached());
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
  EXPECT_EQ(b.check_update({{"radius_m", 0.0}}), "parameter 'radius_m' must be (0, 10000] m");  // the contract's range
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

TEST(WallTracker, HitPointsAreInTheEarthFrame) {
  // Heading east (90 deg) at (10, 5): the port transducer (mount (0, -0.35), axis (0, -1)) looks
  // north; a 3 m echo is 3.35 m north of the vehicle.
  const Point2 p = hit_point(10.0, 5.0, 90.0, 0.0, -0.35, 0.0, -1.0, 3.0);
  EXPECT_NEAR(p.x_m, 13.35, 1e-12);
  EXPECT_NEAR(p.y_m, 5.0, 1e-12);
}

TEST(WallTracker, FitsTheWallAndGivesDistanceAndAngle) {
  // A wall along x = 39 (running east), on the port side of a vehicle heading east at x = 36.
  WallTracker t(-1, 3.0);
  EXPECT_FALSE(t.wall(36, 10, 90).has_value());  // nothing seen yet
  for (int i = 0; i < 20; ++i) t.add_echo(0.1 * i, {39.0, 10.0 + 0.08 * i});
  auto w = t.wall(36.0, 11.6, 90.0);
  ASSERT_TRUE(w.has_value());
  EXPECT_FALSE(w->corner);
  EXPECT_NEAR(w->distance_m, 3.0, 1e-9);
  EXPECT_NEAR(w->direction_deg, 90.0, 1e-9);
  EXPECT_NEAR(w->angle_deg, 0.0, 1e-9);
  // Turned 10 deg to port (heading 80): closing on the port wall, +10; to starboard, -10.
  EXPECT_NEAR(t.wall(36.0, 11.6, 80.0)->angle_deg, 10.0, 1e-9);
  EXPECT_NEAR(t.wall(36.0, 11.6, 100.0)->angle_deg, -10.0, 1e-9);
  // With the sonar's noise (sigma 0.057 m) on each of the 20 hits over 1.5 m the direction's
  // standard error is 0.057 / sqrt(sum (s - mean)^2) = 0.057 / 2.06 rad = 1.6 deg; within 3 sigma.
  WallTracker noisy(-1, 3.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.057);
  for (int i = 0; i < 20; ++i) noisy.add_echo(0.1 * i, {39.0 + noise(rng), 10.0 + 0.08 * i});
  EXPECT_NEAR(noisy.wall(36.0, 11.6, 90.0)->direction_deg, 90.0, 3 * 1.6);
  // The distance, 0.84 m past the hits' centroid: sqrt(0.057^2 / 20 + (0.84 * 0.057 / 2.06)^2) = 0.027 m.
  EXPECT_NEAR(noisy.wall(36.0, 11.6, 90.0)->distance_m, 3.0, 3 * 0.027);
  // Points older than the window are forgotten.
  t.add_echo(10.0, {39.0, 20.0});
  EXPECT_EQ(t.points(), 1u);
}

TEST(WallTracker, AtTheWallsEndItGoesRoundTheLastHitOnACircle) {
  WallTracker t(-1, 3.0);
  for (int i = 0; i < 20; ++i) t.add_echo(0.1 * i, {39.0, 10.0 + 0.08 * i});
  t.add_no_echo(2.0);  // the wall ends: the last hit (39, 11.52) is the corner
  // Abeam of it, 3 m south: the tangent runs east, distance 3, angle 0.
  auto w = t.wall(36.0, 11.52, 90.0);
  ASSERT_TRUE(w && w->corner);
  EXPECT_NEAR(w->distance_m, 3.0, 1e-9);
  EXPECT_NEAR(w->angle_deg, 0.0, 1e-9);
  // Past it (3 m east, 3 m south): the corner is 45 deg behind the port beam; keeping the circle
  // means heading north-east (45 deg): angle 0 there, heading east is 45 deg off it (turn to port).
  w = t.wall(36.0, 14.52, 45.0);
  EXPECT_NEAR(w->distance_m, std::sqrt(18.0), 1e-9);
  EXPECT_NEAR(w->angle_deg, 0.0, 1e-9);
  EXPECT_NEAR(t.wall(36.0, 14.52, 90.0)->angle_deg, -45.0, 1e-9);
  // Echoes after a gap are a new wall: the old points do not enter its fit.
  t.add_echo(3.0, {40.0, 15.0});
  EXPECT_EQ(t.points(), 1u);
  EXPECT_TRUE(t.wall(36.0, 14.52, 45.0)->corner);  // too few for a line yet
}

BehaviorConfig wall_config() {
  BehaviorConfig c;
  c.name = "wall";
  c.kind = "follow_wall";
  c.rules = kRules / "follow_wall.fll";
  c.params = {{"side", -1.0}, {"standoff_m", 3.0}};
  return c;
}

Echo echo(double range_m, double mount_y, double axis_y, double t_s, Echo::Status status = Echo::kEcho) {
  Echo e;
  e.fresh = e.fresh_reading = true;
  e.status = status;
  e.range_m = range_m;
  e.mount_y_m = mount_y;
  e.axis_x = axis_y == 0 ? 1.0 : 0.0;
  e.axis_y = axis_y;
  e.t_s = t_s;
  return e;
}

TEST(Behavior, FollowWallOnPortMirrorsItsRulesAndSitsOutBlind) {
  Behavior b(wall_config());
  Perception in;
  in.nav = {36.0, 10.0, 3.0, 90.0, 0.8};
  in.forward = echo(0, 0, 0, 0, Echo::kNoEcho);
  in.starboard = echo(0, 0.35, 1.0, 0, Echo::kNoEcho);
  // Nothing on the port side yet: an opinion on surge, none on the turn.
  in.port = echo(0, -0.35, -1.0, 0.0, Echo::kNoEcho);
  auto p = b.propose(in);
  EXPECT_TRUE(std::isnan(p.outputs.at("turn_deg")));
  EXPECT_NEAR(p.outputs.at("surge_mps"), 0.8, 1e-9);
  // The pier's wall 4 m north (the vehicle's centre 4 m from it, 1 m too far), along its path:
  // desired angle 30 deg towards a port wall, i.e. a turn of -30 deg.
  for (int i = 0; i < 20; ++i) {
    in.t_s = 0.1 * (i + 1);
    in.nav.y_m = 10.0 + 0.08 * i;
    in.port = echo(4.0 - 0.35, -0.35, -1.0, in.t_s);
    p = b.propose(in);
  }
  EXPECT_NEAR(p.outputs.at("turn_deg"), -30.0, 1e-6);
  // A stale side sonar: it sits out.
  in.port.fresh = false;
  p = b.propose(in);
  EXPECT_TRUE(b.starved());
  EXPECT_EQ(p.activation, 0.0);
}

TEST(Behavior, ADeadlineTimesOutOnceUnlessTheGoalIsReachedFirst) {
  BehaviorConfig c = goto_config();
  c.params["timeout_s"] = 5.0;
  Behavior b(c);
  Perception in;
  in.nav = {0, 0, 3, 0, 1.0};
  for (double t = 1.0; t < 5.95; t += 0.1) {  // enabled at 1 s
    in.t_s = t;
    b.propose(in);
    EXPECT_FALSE(b.just_timed_out()) << t;
  }
  in.t_s = 6.0;
  b.propose(in);
  EXPECT_TRUE(b.just_timed_out());
  in.t_s = 6.1;
  b.propose(in);
  EXPECT_FALSE(b.just_timed_out());  // once
  // A new goal restarts the timer; reached before the deadline, it never times out.
  b.update(true, 1.0, {{"x_m", 0.5}});
  for (double t = 7.0; t < 20.0; t += 0.1) {
    in.t_s = t;
    b.propose(in);
    EXPECT_FALSE(b.just_timed_out()) << t;
  }
  EXPECT_TRUE(b.reached());
}

TEST(Behavior, SideAndTimeoutParametersAreChecked) {
  Behavior b(wall_config());
  EXPECT_EQ(b.check_update({{"side", 1.0}, {"timeout_s", 30.0}}), "");
  EXPECT_NE(b.check_update({{"side", 0.5}}).find("'side' must be 1 (starboard) or -1 (port)"), std::string::npos);
  EXPECT_EQ(b.check_update({{"timeout_s", -1.0}}), "parameter 'timeout_s' must be [0, 1e+09] s");
  EXPECT_EQ(b.check_update({{"standoff_m", 0.0}}), "parameter 'standoff_m' must be (0, 1000] m");
}

TEST(Monitors, EachSituationIsRaisedOnceAndReArmedWhenOver) {
  Monitors m({3.0, 150.0, 1.0});
  Echo forward = echo(10.0, 0, 0, 0), port = echo(10.0, -0.35, -1, 0), starboard = echo(10.0, 0.35, 1, 0);
  MonitorInputs in;
  in.forward = &forward, in.port = &port, in.starboard = &starboard;
  in.heard[0] = in.heard[1] = in.heard[2] = true;
  in.nav_age_s = 0.05;
  in.bottle_bar = 200.0;
  EXPECT_TRUE(m.update(in).empty());
  const auto only = [](const std::vector<Raised>& r, Situation s) { return r.size() == 1 && r[0].situation == s; };
  // Obstacle: within 3 m ahead, once; not again at 3.5 m (not 1 m further); again after 4 m.
  forward.range_m = 2.9;
  EXPECT_TRUE(only(m.update(in), Situation::kObstacle));
  EXPECT_TRUE(m.update(in).empty());
  forward.range_m = 3.5;
  EXPECT_TRUE(m.update(in).empty());
  forward.range_m = 2.5;
  EXPECT_TRUE(m.update(in).empty());
  forward.range_m = 4.0;
  EXPECT_TRUE(m.update(in).empty());
  forward.range_m = 2.5;
  EXPECT_TRUE(only(m.update(in), Situation::kObstacle));
  forward.status = Echo::kNoEcho;  // nothing ahead: clear
  EXPECT_TRUE(m.update(in).empty());
  // Navigation silent over 1 s: once, and again after it came back.
  in.nav_age_s = 1.2;
  auto r = m.update(in);
  ASSERT_TRUE(only(r, Situation::kNavStale));
  EXPECT_EQ(r[0].detail, "nav/state silent for 1.2 s");
  EXPECT_TRUE(m.update(in).empty());
  in.nav_age_s = 0.05;
  EXPECT_TRUE(m.update(in).empty());
  in.nav_age_s = 2.0;
  EXPECT_TRUE(only(m.update(in), Situation::kNavStale));
  in.nav_age_s = 0.05;
  // A transducer heard before falls silent; one never heard is not missed.
  port.fresh = false;
  r = m.update(in);
  ASSERT_TRUE(only(r, Situation::kSonarStale));
  EXPECT_EQ(r[0].detail, "sensors/sonar silent: port");
  EXPECT_TRUE(m.update(in).empty());
  in.heard[1] = false;
  EXPECT_TRUE(m.update(in).empty());
  // Bottle below 150 bar once; re-armed above 151.
  in.bottle_bar = 149.9;
  EXPECT_TRUE(only(m.update(in), Situation::kBottleLow));
  in.bottle_bar = 150.5;
  EXPECT_TRUE(m.update(in).empty());
  in.bottle_bar = 149.0;
  EXPECT_TRUE(m.update(in).empty());
  in.bottle_bar = 151.5;
  m.update(in);
  in.bottle_bar = 149.0;
  EXPECT_TRUE(only(m.update(in), Situation::kBottleLow));
  // Without limits configured, neither obstacle nor bottle is watched.
  Monitors quiet(MonitorConfig{});
  forward.status = Echo::kEcho;
  forward.range_m = 0.5;
  EXPECT_TRUE(quiet.update(in).empty());
}

}  // namespace
}  // namespace devre::reactive_core
