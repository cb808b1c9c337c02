// One control tick of the reactive layer's core: every shipped behaviour kind enabled (keep
// heading, keep depth, go to point, surface, avoid obstacle, follow wall with its line fit, teleop)
// proposing from a navigation sample, the sonar and the joystick, the monitors, the coordinator
// merging, the set point made; against fuzzylite's own evaluation of one rule base alone, measured in the same
// run. Target (issue: reactive layer): the whole tick under 100 us.
//
//   build/tests/bench/bench_reactive --benchmark_repetitions=7 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "reactive/behaviors.h"
#include "reactive/coordinator.h"
#include "reactive/monitors.h"
#include "reactive/rule_base.h"

namespace {

using namespace devre::reactive_core;
const std::filesystem::path kRules = std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/rules";

void BM_FuzzyliteGoToPointAlone(benchmark::State& state) {
  RuleBase rb = RuleBase::load(kRules / "go_to_point.fll", reactive_vocabulary());
  double bearing = -170;
  for (auto _ : state) {
    bearing = bearing > 170 ? -170 : bearing + 0.7;
    auto r = rb.evaluate({{"bearing_error_deg", bearing}, {"distance_m", 12.0}, {"speed_goal_mps", 1.0}, {"depth_error_m", 0.5}});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_FuzzyliteGoToPointAlone);

BehaviorConfig config(const std::string& name, const std::string& kind, std::map<std::string, double> params,
                      bool dominant = false) {
  BehaviorConfig c;
  c.name = name;
  c.kind = kind;
  c.rules = kRules / (kind + ".fll");
  c.dominant = dominant;
  c.params = std::move(params);
  return c;
}

Echo reading(double range_m, double mount_y, double axis_x, double axis_y) {
  Echo e;
  e.fresh = e.fresh_reading = true;
  e.status = Echo::kEcho;
  e.range_m = range_m;
  e.mount_y_m = mount_y;
  e.axis_x = axis_x;
  e.axis_y = axis_y;
  return e;
}

void BM_ReactiveTick(benchmark::State& state) {
  std::vector<Behavior> behaviors;
  behaviors.emplace_back(config("heading", "keep_heading", {{"heading_deg", 45.0}}));
  behaviors.emplace_back(config("depth", "keep_depth", {{"depth_m", 3.0}}));
  behaviors.emplace_back(config("goto", "go_to_point", {{"x_m", 1000.0}, {"y_m", 500.0}}));
  behaviors.emplace_back(config("up", "surface", {}, true));
  behaviors.emplace_back(config("avoid", "avoid_obstacle", {{"distance_m", 3.0}}, true));
  behaviors.emplace_back(config("wall", "follow_wall", {{"side", -1.0}, {"standoff_m", 3.0}}));
  behaviors.emplace_back(config("joystick", "teleop", {}, true));
  Monitors monitors({3.0, 150.0, 1.0});
  Perception in;
  in.nav = {36.0, 10.0, 2.5, 90.0, 0.8};
  in.forward = reading(20.0, 0.0, 1.0, 0.0);
  in.port = reading(2.65, -0.35, 0.0, -1.0);
  in.starboard = reading(25.0, 0.35, 0.0, 1.0);
  in.joystick = {true, 0.3, 0.0, 0.0, 0.1};
  MonitorInputs mi;
  mi.nav_age_s = 0.05;
  mi.forward = &in.forward, mi.port = &in.port, mi.starboard = &in.starboard;
  mi.heard[0] = mi.heard[1] = mi.heard[2] = true;
  mi.bottle_bar = 190.0;
  for (auto _ : state) {  // the vehicle runs along a wall 3 m to port, its sonar seeing it
    in.t_s += 0.1;
    in.port.t_s = in.t_s;
    in.nav.y_m += 0.08;
    in.nav.heading_deg = in.nav.heading_deg > 95 ? 85 : in.nav.heading_deg + 0.7;
    auto raised = monitors.update(mi);
    std::vector<Proposal> proposals;
    for (auto& b : behaviors) proposals.push_back(b.propose(in));
    auto sp = make_setpoint(coordinate(proposals), in.nav);
    benchmark::DoNotOptimize(sp);
    benchmark::DoNotOptimize(raised);
  }
}
BENCHMARK(BM_ReactiveTick);

}  // namespace

BENCHMARK_MAIN();
