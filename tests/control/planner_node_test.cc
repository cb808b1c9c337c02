// The deliberative and execution layers over a real bus, in real time
// (tests/data/scenarios/planner_node.yaml): an operator's mission/request adds a waypoint, and the
// plan's next revision has it, with its reason; bad requests (a repeated id, not a waypoint, inside
// the terrain, a NaN) are rejected and counted, and the plan in force is untouched; a pause and a
// resume over the bus hold and resume the task.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "eventually.h"
#include "scenario_host.h"

namespace devre {
namespace {

class PlannerNode : public test::ScenarioHostTest {
 protected:
  PlannerNode() : ScenarioHostTest("tests/data/scenarios/planner_node.yaml", 0.2) {}
};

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

TEST_F(PlannerNode, AnAddedWaypointIsPlannedAndBadRequestsAreRejectedAndCounted) {
  Participant probe(domain_id(), "probe-planner");
  auto requests = probe.writer(topics::kMissionRequest, {common::SOURCE_REAL, "console"});
  auto plans = probe.reader(topics::kMissionPlan, 16);
  auto commands = probe.reader(topics::kBehaviors, 16);
  auto health = probe.reader(topics::kHealth, 256);
  // The first revision: the free waypoints ordered at the start.
  std::optional<mission::MissionPlan> plan;
  ASSERT_TRUE(test::eventually([&] {
    for (auto& p : plans.take()) plan = p;
    return plan && plan->revision() >= 1;
  }, std::chrono::seconds(10)));
  EXPECT_EQ(plan->revision(), 1u);
  EXPECT_NE(plan->reason().find("order dive -> "), std::string::npos) << plan->reason();
  ASSERT_TRUE(test::eventually([&] { return requests.matched() > 0; }));

  const auto rejected = [&] {
    std::uint64_t n = 0;
    for (const auto& h : health.take()) {
      if (h.header().source_id() == "deliberative") n = h.rejected();
    }
    return n;
  };
  // Bad requests, each sent until its rejection is counted.
  mission::MissionRequest repeated = add("w1", 10, 10, 3);   // w1 is in the plan
  mission::MissionRequest inside = add("pier", 41, 20, 3);   // inside the dock's pier
  mission::MissionRequest not_goto = add("hold", 10, 10, 3);
  not_goto.new_task().kind(mission::TASK_HOLD);
  mission::MissionRequest nan = add("nan", std::numeric_limits<double>::quiet_NaN(), 10, 3);  // the validated read's
  std::uint64_t count = 0;
  for (auto* bad : {&repeated, &inside, &not_goto, &nan}) {
    const std::uint64_t before = count;
    EXPECT_TRUE(test::eventually([&] {
      requests.write(*bad);
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      count = std::max(count, rejected());
      return count > before;
    }, std::chrono::seconds(10))) << bad->new_task().id();
  }
  // None of them changed the plan.
  for (auto& p : plans.take()) EXPECT_EQ(p.revision(), 1u) << p.reason();

  // A good one: the next revision has it, free, with the reason.
  mission::MissionRequest good = add("extra", 12, -2, 3);
  requests.write(good);
  ASSERT_TRUE(test::eventually([&] {
    for (auto& p : plans.take()) plan = p;
    return plan->revision() >= 2;
  }, std::chrono::seconds(10)));
  EXPECT_EQ(plan->revision(), 2u);
  EXPECT_NE(plan->reason().find("added extra"), std::string::npos) << plan->reason();
  bool has = false;
  for (const auto& t : plan->tasks()) has |= t.id() == "extra" && t.free();
  EXPECT_TRUE(has);

  // Pause: mission/status says paused and the task's clock stands still; resume: running, and
  // the clock goes on from where it stood.
  auto status = probe.reader(topics::kMissionStatus, 64);
  mission::MissionRequest pause;
  pause.kind(mission::REQUEST_PAUSE);
  requests.write(pause);
  std::optional<mission::MissionStatus> st;
  ASSERT_TRUE(test::eventually([&] {
    for (auto& x : status.take()) st = x;
    return st && st->state() == mission::MISSION_PAUSED;
  }, std::chrono::seconds(10)));
  const double frozen = st->task_elapsed_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (auto& x : status.take()) st = x;
  EXPECT_EQ(st->state(), mission::MISSION_PAUSED);
  EXPECT_DOUBLE_EQ(st->task_elapsed_s(), frozen);
  EXPECT_EQ(st->current_task(), "dive");
  mission::MissionRequest resume;
  resume.kind(mission::REQUEST_RESUME);
  requests.write(resume);
  ASSERT_TRUE(test::eventually([&] {
    for (auto& x : status.take()) st = x;
    return st && st->state() == mission::MISSION_RUNNING && st->task_elapsed_s() > frozen;
  }, std::chrono::seconds(10)));
  EXPECT_LT(st->task_elapsed_s(), frozen + 0.45);  // not the 0.5 s it was paused
}

}  // namespace
}  // namespace devre
