// The safety supervisor's core (safety/supervisor.h) without a bus: each rule trips on its
// condition and on nothing else, after for_s; the level escalates and holds until a reset, which
// is refused while a rule holds; the rules section's errors name the file, line and key.

#include <gtest/gtest.h>

#include "devre/units.h"
#include "safety/supervisor.h"

namespace devre::safety_core {
namespace {

const std::set<std::string> kComponents{"navigation", "lowlevel", "console", "compass1", "depth", "execution"};

std::vector<Rule> rules(const std::string& text, bool can_abort = true, std::optional<double> max_depth = 200.0) {
  return rules_from_config(ConfigNode::load_string(text, "/s/safety.yaml"), kComponents, max_depth, can_abort);
}

std::string error_of(const std::string& text, bool can_abort = true) {
  try {
    rules(text, can_abort);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A healthy vehicle at (x, y, depth) at time t.
Inputs at(double t_s, double x = 0, double y = 0, double depth = 1) {
  Inputs in;
  in.now_ns = s_to_ns(t_s);
  in.wall_ns = s_to_ns(t_s);
  in.nav = Inputs::Nav{in.now_ns, x, y, depth, 0.01, 0.5, {}};
  in.altitude_m = 5.0;
  in.bottle_bar = 150.0;
  in.leak = false;
  for (const auto& c : kComponents) in.heartbeat_wall_ns[c] = in.wall_ns;
  return in;
}

// The rules' names tripped by one step of a fresh supervisor on `in` (started at 0).
std::vector<std::string> tripped(const std::string& section, const Inputs& in) {
  Supervisor s(rules(section), 0, 0);
  std::vector<std::string> names;
  for (const auto& t : s.step(in)) names.push_back(t.rule);
  return names;
}

using Names = std::vector<std::string>;

TEST(SafetyRules, EachRuleTripsOnItsConditionAndOnNothingElse) {
  const std::string all =
      "max_depth: {depth_m: 10}\n"
      "min_altitude: {altitude_m: 1}\n"
      "cage: {polygon_m: [[-10, -10], [-10, 10], [10, 10], [10, -10]]}\n"
      "nav_stale: {after_s: 1, max_depth_sigma_m: 1, max_position_sigma_m: 5}\n"
      "sensor_faulted: {sensors: [compass1]}\n"
      "bottle_low: {min_bar: 20}\n"
      "leak: {}\n"
      "component_missing: {components: [lowlevel], after_s: 3}\n"
      "link_lost: {after_s: 10}\n";
  EXPECT_EQ(tripped(all, at(5)), Names{}) << "a healthy vehicle trips nothing";

  auto in = at(5, 0, 0, 10.5);
  EXPECT_EQ(tripped(all, in), Names{"max_depth"});
  in = at(5);
  in.altitude_m = 0.8;
  EXPECT_EQ(tripped(all, in), Names{"min_altitude"});
  in = at(5, 10.5, 0);
  EXPECT_EQ(tripped(all, in), Names{"cage"});
  EXPECT_EQ(tripped(all, at(5, 10.0, 3.0)), Names{}) << "on the cage's edge is inside";
  in = at(5);
  in.nav->seen_ns = s_to_ns(3.9);
  EXPECT_EQ(tripped(all, in), Names{"nav_stale"}) << "1.1 s without nav/state";
  in.nav->seen_ns = s_to_ns(4.0);
  EXPECT_EQ(tripped(all, in), Names{}) << "exactly after_s is not yet stale";
  in = at(5);
  in.nav.reset();
  EXPECT_EQ(tripped(all, in), Names{}) << "no nav/state yet: the start-up's grace (30 s)";
  in = at(31);
  in.nav.reset();
  EXPECT_EQ(tripped(all, in), Names{"nav_stale"});
  in = at(5);
  in.nav->depth_var_m2 = 1e6;
  EXPECT_EQ(tripped(all, in), Names{}) << "the depth not known yet (no pressure reading): the start-up's grace";
  in = at(31);
  in.nav->depth_var_m2 = 1e6;
  EXPECT_EQ(tripped(all, in), Names{"nav_stale"}) << "no depth 31 s into the run";
  in = at(5);
  in.nav->depth_var_m2 = 1.21;
  EXPECT_EQ(tripped(all, in), Names{"nav_stale"}) << "depth sigma 1.1 m";
  in = at(5);
  in.nav->position_var_m2 = 26;
  EXPECT_EQ(tripped(all, in), Names{"nav_stale"});
  in = at(5);
  in.nav->sensors_faulted = {"compass2: silent for 2.0 s"};
  EXPECT_EQ(tripped(all, in), Names{}) << "only the listed sensors";
  in.nav->sensors_faulted = {"compass1: stuck (the same reading for 2.0 s)"};
  EXPECT_EQ(tripped(all, in), Names{"sensor_faulted"});
  in = at(5);
  in.bottle_bar = 19.9;
  EXPECT_EQ(tripped(all, in), Names{"bottle_low"});
  in = at(5);
  in.leak = true;
  EXPECT_EQ(tripped(all, in), Names{"leak"});
  in = at(5);
  in.heartbeat_wall_ns["lowlevel"] = s_to_ns(1.9);
  EXPECT_EQ(tripped(all, in), Names{"component_missing"});
  in = at(12);
  in.heartbeat_wall_ns["console"] = s_to_ns(1.5);
  EXPECT_EQ(tripped(all, in), Names{"link_lost"}) << "silent 10.5 s";
  in.heartbeat_wall_ns.erase("console");  // never heard: a start-up grace of 30 s
  EXPECT_EQ(tripped(all, in), Names{});
  in = at(31);
  in.heartbeat_wall_ns.erase("console");
  EXPECT_EQ(tripped(all, in), Names{"link_lost"}) << "never heard in 31 s";
  in.lockstep = true;  // a component cannot go missing in lockstep: the clock would stop
  EXPECT_EQ(tripped(all, in), Names{});
}

TEST(SafetyRules, TheVehicleFilesDepthIsAlwaysWatched) {
  const auto r = rules("{}");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].name, "max_depth");
  EXPECT_DOUBLE_EQ(r[0].limit, 200.0);
  EXPECT_EQ(r[0].level, Level::kAbort);
  EXPECT_EQ(rules("{}", false)[0].level, Level::kEmergency) << "nothing to abort to: the thrusters stop";
  EXPECT_TRUE(rules("{}", true, std::nullopt).empty());
}

TEST(Supervisor, ARuleTripsAfterItsConditionHeldForS) {
  Supervisor s(rules("max_depth: {depth_m: 10, for_s: 2, level: warn}"), 0, 0);
  EXPECT_TRUE(s.step(at(1, 0, 0, 11)).empty());
  EXPECT_TRUE(s.step(at(2.9, 0, 0, 11)).empty());
  const auto t = s.step(at(3.0, 0, 0, 11));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].since_ns, s_to_ns(3.0));
  EXPECT_NE(t[0].detail.find("depth 11.00 m"), std::string::npos) << t[0].detail;
  EXPECT_TRUE(s.step(at(3.1, 0, 0, 11)).empty()) << "one trip while it holds";
  EXPECT_TRUE(s.step(at(4, 0, 0, 9)).empty());
  EXPECT_TRUE(s.step(at(5, 0, 0, 11)).empty()) << "held again: for_s counts afresh";
  EXPECT_EQ(s.step(at(7, 0, 0, 11)).size(), 1u) << "and it trips again";
  EXPECT_EQ(s.trips().size(), 2u);
}

TEST(Supervisor, TheLevelEscalatesHoldsAndIsResetOnlyWhenNothingHolds) {
  Supervisor s(rules("sensor_faulted: {level: warn}\nleak: {level: emergency}\nmax_depth: {depth_m: 10}"), 0, 0);
  auto in = at(1);
  in.nav->sensors_faulted = {"depth: silent for 1.5 s"};
  s.step(in);
  EXPECT_EQ(s.level(), Level::kWarn);
  s.step(at(2, 0, 0, 12));
  EXPECT_EQ(s.level(), Level::kAbort);
  in = at(3);
  in.leak = true;
  s.step(in);
  EXPECT_EQ(s.level(), Level::kEmergency);
  s.step(at(4, 0, 0, 12));
  EXPECT_EQ(s.level(), Level::kEmergency) << "a lower trip does not lower the level";
  EXPECT_EQ(s.active(), Names{"max_depth"});
  std::string why;
  EXPECT_FALSE(s.reset(why));
  EXPECT_EQ(why, "refused: max_depth still holds");
  EXPECT_EQ(s.level(), Level::kEmergency);
  s.step(at(5));
  EXPECT_EQ(s.level(), Level::kEmergency) << "it holds after every rule has cleared";
  EXPECT_TRUE(s.active().empty());
  EXPECT_TRUE(s.reset(why));
  EXPECT_EQ(s.level(), Level::kOk);
  EXPECT_TRUE(s.trips().empty());
  EXPECT_EQ(s.resets(), 1u);
}

TEST(SafetyCage, InsideFollowsTheEvenOddRule) {
  const std::vector<Point> l{{0, 0}, {0, 10}, {5, 10}, {5, 5}, {10, 5}, {10, 0}};  // an L
  EXPECT_TRUE(inside(l, {2, 8}));
  EXPECT_TRUE(inside(l, {8, 2}));
  EXPECT_FALSE(inside(l, {8, 8})) << "the notch";
  EXPECT_FALSE(inside(l, {-1, 5}));
  EXPECT_TRUE(inside(l, {0, 5})) << "an edge";
}

TEST(SafetyRules, BadRulesAreRefusedNamingTheFileLineAndKey) {
  EXPECT_NE(error_of("cage: {polygon_m: [[0, 0], [1, 1]]}").find("/s/safety.yaml:1:"), std::string::npos);
  EXPECT_NE(error_of("cage: {polygon_m: [[0, 0], [1, 1]]}").find("at least three corners (has 2)"), std::string::npos);
  EXPECT_NE(error_of("cage: {polygon_m: [[0, 0, 1], [1, 1], [2, 0]]}").find("a corner is [x, y]"), std::string::npos);
  EXPECT_NE(error_of("max_dept: {depth_m: 3}").find("unknown rule 'max_dept' (allowed: max_depth, min_altitude"),
            std::string::npos);
  EXPECT_NE(error_of("leak: {level: panic}").find("level"), std::string::npos);
  EXPECT_NE(error_of("leak: {level: abort}", false).find("no mission layer"), std::string::npos);
  EXPECT_NE(error_of("component_missing: {components: [lowlevl]}").find("no component 'lowlevl' in the scenario"),
            std::string::npos);
  EXPECT_NE(error_of("link_lost: {component: surface}").find("no component 'surface'"), std::string::npos);
  EXPECT_NE(error_of("max_depth: {depth_m: -1}").find("depth_m"), std::string::npos);
  EXPECT_NE(error_of("leak: {levl: warn}").find("levl"), std::string::npos);
  EXPECT_EQ(error_of("leak: {level: emergency}", false), "");
  EXPECT_EQ(rules("leak: {}", false)[0].level, Level::kEmergency) << "its default abort, with nothing to abort to";
  EXPECT_EQ(rules("leak: {}", true)[0].level, Level::kAbort);
}

}  // namespace
}  // namespace devre::safety_core
