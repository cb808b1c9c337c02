// The deliberative and execution layers over a real bus, in lockstep scenario time
// (tests/data/scenarios/planner_node.yaml): an operator's mission/request adds a waypoint, and the
// plan's next revision has it, with its reason; bad requests (a repeated id, not a waypoint, inside
// the terrain, a NaN) are rejected and counted, and the plan in force is untouched; a pause and a
// resume over the bus hold and resume the task.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "lockstep_run.h"

namespace devre {
namespace {

mission::MissionRequest add(const std::string& id, double x, double y, double depth) {
  mission::MissionRequest r;
  r.kind(mission::REQUEST_ADD_TASK);
  r.new_task().id(id);
  r.new_task().kind(mission::TASK_GOTO);
  r.new_task().has_target(true);
  r.new_task().has_depth(true);
  r.new_task().target_E_m().x(x);
  r.new_task().target_E_m().y(y);
  r.new_task().target_E_m().z(depth);
  r.new_task().tolerance_m(1.5);
  r.new_task().speed_mps(1.0);
  return r;
}

// The operator's probe at 20 Hz: at 0.5 s the first revision is in; four bad requests at 0.5,
// 0.7, 0.9 and 1.1 s; a good one at 1.5 s; a pause at 2 s and a resume at 2.8 s; the run ends at
// 3 s.
TEST(PlannerNode, AnAddedWaypointIsPlannedAndBadRequestsAreRejectedAndCounted) {
  test::LockstepRun run("tests/data/scenarios/planner_node.yaml", 0.2);
  Writer<mission::MissionRequest> requests;
  Reader<mission::MissionPlan> plans;
  Reader<mission::MissionStatus> status;
  std::vector<std::pair<std::int64_t, mission::MissionPlan>> all_plans;  // (received at, plan)
  std::optional<mission::MissionStatus> st, paused, still_paused, resumed;
  mission::MissionRequest repeated = add("w1", 10, 10, 3);   // w1 is in the plan
  mission::MissionRequest inside = add("pier", 41, 20, 3);   // inside the dock's pier
  mission::MissionRequest not_goto = add("hold", 10, 10, 3);
  not_goto.new_task().kind(mission::TASK_HOLD);
  mission::MissionRequest nan = add("nan", std::numeric_limits<double>::quiet_NaN(), 10, 3);  // the validated read's
  mission::MissionRequest good = add("extra", 12, -2, 3);
  mission::MissionRequest pause, resume;
  pause.kind(mission::REQUEST_PAUSE);
  resume.kind(mission::REQUEST_RESUME);
  run.probe(
      20.0,
      [&](Context& ctx) {
        requests = ctx.bus().writer(topics::kMissionRequest, {common::SOURCE_REAL, "console"});
        plans = ctx.bus().reader(topics::kMissionPlan, 16);
        status = ctx.bus().reader(topics::kMissionStatus, 64);
      },
      [&](Context& ctx, std::uint64_t k) {
        for (auto& p : plans.take()) all_plans.emplace_back(ctx.now_ns(), std::move(p));
        for (auto& x : status.take()) st = std::move(x);
        if (k == 10) requests.write(repeated);
        if (k == 14) requests.write(inside);
        if (k == 18) requests.write(not_goto);
        if (k == 22) requests.write(nan);
        if (k == 30) requests.write(good);
        if (k == 40) requests.write(pause);
        if (k == 45) paused = st;
        if (k == 55) still_paused = st;
        if (k == 56) requests.write(resume);
        if (k == 60) resumed = st;
      });
  ASSERT_TRUE(run.run(3.0));

  // The first revision: the free waypoints ordered at the start.
  ASSERT_FALSE(all_plans.empty());
  EXPECT_LE(all_plans.front().first, s_to_ns(0.5));
  EXPECT_EQ(all_plans.front().second.revision(), 1u);
  EXPECT_NE(all_plans.front().second.reason().find("order dive -> "), std::string::npos) << all_plans.front().second.reason();
  // The bad requests rejected and counted; none of them changed the plan.
  EXPECT_EQ(run.health("deliberative").rejected(), 4u) << run.health("deliberative").last_reject();
  for (const auto& [ns, p] : all_plans) {
    if (ns <= s_to_ns(1.5)) {
      EXPECT_EQ(p.revision(), 1u) << p.reason();
    }
  }
  // The good one: the next revision has it, free, with the reason.
  const mission::MissionPlan& plan = all_plans.back().second;
  EXPECT_EQ(plan.revision(), 2u);
  EXPECT_NE(plan.reason().find("added extra"), std::string::npos) << plan.reason();
  bool has = false;
  for (const auto& t : plan.tasks()) has |= t.id() == "extra" && t.free();
  EXPECT_TRUE(has);

  // Pause: mission/status says paused and the task's clock stands still; resume: running, and
  // the clock goes on from where it stood.
  ASSERT_TRUE(paused && still_paused && resumed);
  EXPECT_EQ(paused->state(), mission::MISSION_PAUSED);
  EXPECT_EQ(still_paused->state(), mission::MISSION_PAUSED);
  EXPECT_DOUBLE_EQ(still_paused->task_elapsed_s(), paused->task_elapsed_s()) << "0.5 s later";
  EXPECT_EQ(still_paused->current_task(), "dive");
  EXPECT_EQ(resumed->state(), mission::MISSION_RUNNING);
  EXPECT_GT(resumed->task_elapsed_s(), paused->task_elapsed_s());
  EXPECT_LT(resumed->task_elapsed_s(), paused->task_elapsed_s() + 0.45) << "not the 0.8 s it was paused";
}

}  // namespace
}  // namespace devre
