// The mission-to-behaviour contract (devre/behaviors.h) and its users: one table of keys, units,
// ranges and defaults that the reactive kinds, the mission loader, the deliberative layer's added
// waypoints and the validated read of control/behaviors all hold to.

#include <gtest/gtest.h>

#include <cmath>

#include "devre/behaviors.h"
#include "devre/runtime/validate.h"
#include "execution/mission.h"

namespace devre {
namespace {

TEST(BehaviorContract, EveryKindsParametersAreInTheTableWithDefaultsInTheirRange) {
  ASSERT_FALSE(behaviors::kinds().empty());
  for (const auto& [kind, spec] : behaviors::kinds()) {
    for (const auto& [key, def] : spec.params) {
      const behaviors::ParamSpec* p = behaviors::param(key);
      ASSERT_NE(p, nullptr) << kind << "." << key << " is not in the table";
      if (def && std::isfinite(*def)) {
        EXPECT_EQ(p->check(*def), "") << kind << "." << key << " default " << *def;
      }
    }
  }
  for (const auto& [key, p] : behaviors::params()) {
    EXPECT_EQ(key, p.key);
    EXPECT_FALSE(p.meaning.empty()) << key;
  }
}

TEST(BehaviorContract, CheckRefusesAnUnknownKeyAValueNotFiniteAndOneOutOfRange) {
  EXPECT_EQ(behaviors::check("depth_m", 3.0), "");
  EXPECT_EQ(behaviors::check("depth_m", kDeepestOceanM), "");
  EXPECT_NE(behaviors::check("depht_m", 3.0).find("unknown parameter 'depht_m' (known: "), std::string::npos);
  EXPECT_EQ(behaviors::check("depth_m", NAN), "parameter 'depth_m' not finite");
  EXPECT_EQ(behaviors::check("depth_m", -0.5), "parameter 'depth_m' must be [0, 11000] m");
  EXPECT_EQ(behaviors::check("depth_m", 11000.5), "parameter 'depth_m' must be [0, 11000] m");
  EXPECT_EQ(behaviors::check("speed_mps", 0.0), "parameter 'speed_mps' must be (0, 20] m/s");
  EXPECT_EQ(behaviors::check("side", 0.5), "parameter 'side' must be 1 (starboard) or -1 (port)");
  EXPECT_EQ(behaviors::check("side", -1.0), "");
}

control::BehaviorCommand command(const std::string& key, double value) {
  control::BehaviorCommand c;
  control::BehaviorActivation a;
  a.name("depth");
  a.enabled(true);
  a.priority(1.0);
  common::Parameter p;
  p.key(key);
  p.value(value);
  a.parameters().push_back(p);
  c.behaviors().push_back(a);
  return c;
}

TEST(BehaviorContract, TheValidatedReadOfACommandHoldsToTheContract) {
  EXPECT_FALSE(invalid(command("depth_m", 3.0)).has_value());
  const auto unknown = invalid(command("depht_m", 3.0));
  ASSERT_TRUE(unknown.has_value());
  EXPECT_EQ(unknown->field, "behaviors[0].parameters[0] depht_m");
  EXPECT_NE(unknown->why.find("unknown parameter"), std::string::npos) << unknown->why;
  const auto deep = invalid(command("depth_m", 12000.0));
  ASSERT_TRUE(deep.has_value());
  EXPECT_EQ(deep->why, "parameter 'depth_m' must be [0, 11000] m");
  // A set point's depth has the same range.
  control::Setpoint s;
  s.depth_m(-0.5);
  ASSERT_TRUE(invalid(s).has_value());
  EXPECT_EQ(invalid(s)->why, "outside [0, 11000] m");
}

TEST(BehaviorContract, AMissionTasksParametersAreTheContractsNamingTheFilesLine) {
  const std::string text =
      "mission: m\n"
      "tasks:\n"
      "  hover:\n"
      "    kind: behaviors\n"
      "    duration_s: 5\n"
      "    behaviors:\n"
      "      - name: depth\n"
      "        parameters: {depth_m: 2, depht_m: 3}\n";
  try {
    execution_core::read_mission(ConfigNode::load_string(text, "/m/mission.yaml"));
    FAIL() << "a parameter no behaviour takes was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/m/mission.yaml:8:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'depht_m'"), std::string::npos) << e.what();
  }
  const auto ok = execution_core::read_mission(ConfigNode::load_string(
      "mission: m\ntasks:\n  go:\n    kind: goto\n    x_m: 10\n    y_m: 5\n    depth_m: 3\n", "/m/ok.yaml"));
  ASSERT_EQ(ok.tasks.size(), 1u);
  const auto& params = ok.tasks[0].behaviors.at(0).params;
  EXPECT_DOUBLE_EQ(params.at(behaviors::key::kDepth), 3.0) << "an absolute depth, as the contract says";
  EXPECT_DOUBLE_EQ(params.at(behaviors::key::kX), 10.0);
  EXPECT_DOUBLE_EQ(params.at(behaviors::key::kRadius), 1.5) << "the task's tolerance";
}

TEST(BehaviorContract, AnAddedWaypointIsJudgedByTheMissionsChecks) {
  execution_core::MissionChecks checks;
  checks.max_depth_m = 200.0;
  checks.max_depth_from = "garbi.yaml: max_depth_m";
  checks.inside_terrain = [](double x, double, double) { return x > 40.0; };
  execution_core::Task t;
  t.x_m = 10.0;
  t.y_m = 0.0;
  t.depth_m = 150.0;
  EXPECT_EQ(execution_core::unreachable(t, checks), "");
  t.depth_m = 250.0;
  EXPECT_EQ(execution_core::unreachable(t, checks),
            "below the vehicle's maximum operating depth: 250 m > 200 m (garbi.yaml: max_depth_m)");
  t.depth_m = 3.0;
  t.x_m = 41.0;
  EXPECT_EQ(execution_core::unreachable(t, checks), "the waypoint is inside the world's terrain");
  const auto a = execution_core::goto_activation("goto", t);
  EXPECT_EQ(a.name, "goto");
  EXPECT_DOUBLE_EQ(a.params.at("depth_m"), 3.0);
  for (const auto& [key, value] : a.params) EXPECT_EQ(behaviors::check(key, value), "") << key;
}

}  // namespace
}  // namespace devre
