// One control tick of the reactive layer's core: every shipped behaviour enabled (keep heading,
// keep depth, go to point) proposing from a navigation sample, the coordinator merging, the set
// point made; against fuzzylite's own evaluation of one rule base alone, measured in the same
// run. Target (issue: reactive layer): the whole tick under 100 us.
//
//   build/tests/bench/bench_reactive --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <filesystem>

#include "reactive/behaviors.h"
#include "reactive/coordinator.h"
#include "reactive/rule_base.h"

namespace {

using namespace devre::reactive_core;
const std::filesystem::path kRules = std::filesystem::path(DEVRE_SOURCE_DIR) / "scenarios/rules";

void BM_FuzzyliteGoToPointAlone(benchmark::State& state) {
  RuleBase rb = RuleBase::load(kRules / "go_to_point.fll", reactive_vocabulary());
  double bearing = -170;
  for (auto _ : state) {
    bearing = bearing > 170 ? -170 : bearing + 0.7;
    auto r = rb.evaluate({{"bearing_error_deg", bearing}, {"distance_m", 12.0}, {"speed_goal_mps", 1.0}});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_FuzzyliteGoToPointAlone);

void BM_ReactiveTick(benchmark::State& state) {
  std::vector<Behavior> behaviors;
  behaviors.emplace_back(BehaviorConfig{"heading", "keep_heading", kRules / "keep_heading.fll", 1.0, false, true, {{"heading_deg", 45.0}}});
  behaviors.emplace_back(BehaviorConfig{"depth", "keep_depth", kRules / "keep_depth.fll", 1.0, false, true, {{"depth_m", 3.0}}});
  behaviors.emplace_back(BehaviorConfig{"goto", "go_to_point", kRules / "go_to_point.fll", 2.0, false, true,
                                        {{"x_m", 1000.0}, {"y_m", 500.0}, {"speed_mps", 1.0}, {"radius_m", 1.0}}});
  NavSample nav{0, 0, 2.5, 10.0, 1.0};
  for (auto _ : state) {
    nav.heading_deg = nav.heading_deg > 350 ? 0 : nav.heading_deg + 0.7;
    std::vector<Proposal> proposals;
    for (auto& b : behaviors) proposals.push_back(b.propose(nav));
    auto sp = make_setpoint(coordinate(proposals), nav);
    benchmark::DoNotOptimize(sp);
  }
}
BENCHMARK(BM_ReactiveTick);

}  // namespace

BENCHMARK_MAIN();
