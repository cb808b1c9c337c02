// The control execution layer's core without DDS: mission files (the shipped one and bad ones as
// file:line:key errors) and the plan's state machine on synthetic events and times: transitions
// on done, failure and timeout, durations, pause and resume (the task's clock stops), abort, and a
// new plan taken at the next task boundary, never mid-task.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include "devre/runtime/config.h"
#include "execution/executor.h"
#include "execution/mission.h"
#include "execution/planner.h"

namespace devre::execution_core {
namespace {

const std::filesystem::path kSource(DEVRE_SOURCE_DIR);

class MissionFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    const auto p = dir_ / "mission.yaml";
    std::ofstream(p) << text;
    return p;
  }
  // The error's "FILE:LINE:COL: KEY: problem", or "" if the file loads.
  std::string error_of(const std::string& text, const MissionChecks& checks = {}) {
    try {
      load_mission(write(text), checks);
      return "";
    } catch (const ConfigError& e) {
      return e.what();
    }
  }
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() / ("devre_mission_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

TEST_F(MissionFile, TheDockMissionIsThePapersWaypointsWithTheirBehaviours) {
  MissionChecks checks;
  checks.known_behaviors = std::map<std::string, std::string>{
      {"goto", "go_to_point"}, {"depth", "keep_depth"}, {"wall", "follow_wall"}, {"avoid", "avoid_obstacle"}, {"up", "surface"}};
  const Mission m = load_mission(kSource / "scenarios/missions/dock.yaml", checks);
  ASSERT_EQ(m.tasks.size(), 4u);
  EXPECT_EQ(m.start, "approach");
  EXPECT_EQ(m.tasks[0].kind, TaskKind::kGoto);
  EXPECT_EQ(m.tasks[0].x_m, 35.0);
  EXPECT_EQ(m.tasks[0].y_m, 10.0);
  EXPECT_EQ(m.tasks[0].on_done, "dive");
  EXPECT_EQ(m.tasks[0].on_failed, kAbort);
  ASSERT_EQ(m.tasks[0].behaviors.size(), 2u);  // goto and avoid
  EXPECT_EQ(m.tasks[0].behaviors[1].params.at("distance_m"), 2.0);
  EXPECT_EQ(m.tasks[2].kind, TaskKind::kCircumnavigate);
  EXPECT_EQ(m.tasks[2].side, -1.0);  // port
  EXPECT_EQ(*m.tasks[2].done_on, Event::kPositionReached);
  EXPECT_EQ(m.tasks[3].on_done, kEnd);
}

TEST_F(MissionFile, BadMissionsAreOneLineErrorsWithFileLineAndKey) {
  const std::string head = "mission: m\ntasks:\n";
  const auto expect = [&](const std::string& body, const std::string& where, const std::string& what, const MissionChecks& c = {}) {
    const std::string e = error_of(head + body, c);
    EXPECT_NE(e.find(where), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  };
  expect("  a: {kind: fly}\n", "mission.yaml:3:", "tasks.a.kind: unknown task kind 'fly'");
  expect("  a: {kind: dive, depth_m: 3, on: {done: b}}\n", "mission.yaml:3:", "tasks.a.on.done: no task 'b' in the mission");
  expect("  a: {kind: dive, depth_m: 3, on: {done: end}}\n  b: {kind: surface}\n", "mission.yaml:4:",
         "task 'b' is unreachable from the start 'a'");
  expect("  a: {kind: dive, depth_m: 3, timeout_s: -5}\n", "mission.yaml:3:", "tasks.a.timeout_s: out of range");
  expect("  a: {kind: goto, x_m: 1, y_m: 2}\n", "mission.yaml:3:", "tasks.a.depth_m");
  expect("  a: {kind: dive, depth_m: 3, speed: 2}\n", "mission.yaml:3:", "tasks.a.speed: unknown key");
  // A waypoint in the terrain, and a behaviour the reactive layer does not have.
  MissionChecks terrain;
  terrain.inside_terrain = [](double x, double, double) { return x > 10; };
  expect("  a: {kind: goto, x_m: 20, y_m: 0, depth_m: 3}\n", "mission.yaml:3:", "tasks.a.x_m: the waypoint is inside", terrain);
  MissionChecks reactive;
  reactive.known_behaviors = std::map<std::string, std::string>{{"depth", "keep_heading"}};
  expect("  a: {kind: dive, depth_m: 3}\n", "mission.yaml:3:", "behaviour 'depth' is a keep_heading, not a keep_depth", reactive);
  reactive.known_behaviors = std::map<std::string, std::string>{};
  expect("  a: {kind: surface}\n", "mission.yaml:3:", "needs a surface behaviour 'up' in the reactive layer", reactive);
}

Mission three_tasks() {
  Mission m;
  m.id = "m";
  Task go;
  go.id = "go";
  go.kind = TaskKind::kGoto;
  go.x_m = 10, go.y_m = 0, go.depth_m = 2;
  go.done_on = Event::kPositionReached;
  go.timeout_s = 30;
  go.on_done = "hold";
  go.on_timeout = "up";
  go.behaviors = {{"goto", 1.0, {{"x_m", 10.0}}}, {"depth", 1.0, {{"depth_m", 2.0}}}};
  Task hold;
  hold.id = "hold";
  hold.kind = TaskKind::kHold;
  hold.depth_m = 2;
  hold.duration_s = 10;
  hold.on_done = "up";
  hold.behaviors = {{"depth", 1.0, {{"depth_m", 2.0}}}};
  Task up;
  up.id = "up";
  up.kind = TaskKind::kSurface;
  up.done_on = Event::kDepthReached;
  up.on_done = kEnd;
  up.behaviors = {{"up", 1.0, {}}};
  m.tasks = {go, hold, up};
  m.start = "go";
  return m;
}

TEST(Executor, RunsTheTasksOnTheirEventsAndDurations) {
  Executor x(three_tasks());
  EXPECT_EQ(x.state(), MissionState::kIdle);
  auto s = x.start(0.0);
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.command->task_id, "go");
  EXPECT_EQ(s.command->behaviors.size(), 2u);
  EXPECT_EQ(x.state(), MissionState::kRunning);
  // An event for another task, or one that is not this task's, changes nothing.
  EXPECT_FALSE(x.event(1.0, Event::kPositionReached, "hold").command);
  EXPECT_FALSE(x.event(1.0, Event::kDepthReached, "go").command);
  EXPECT_FALSE(x.event(1.0, Event::kObstacle, "go").command);
  // Its done event: on to hold, whose command is the depth alone.
  s = x.event(12.0, Event::kPositionReached, "go", "within 1.5 m");
  ASSERT_EQ(s.ended.size(), 1u);
  EXPECT_EQ(s.ended[0].task, "go");
  EXPECT_EQ(s.ended[0].outcome, Outcome::kDone);
  EXPECT_EQ(s.command->task_id, "hold");
  // hold lasts 10 s on its own clock.
  EXPECT_FALSE(x.tick(21.9).command);
  s = x.tick(22.0);
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.command->task_id, "up");
  // Surfaced: the mission is done and every behaviour off.
  s = x.event(30.0, Event::kDepthReached, "up");
  EXPECT_EQ(x.state(), MissionState::kDone);
  ASSERT_TRUE(s.command);
  EXPECT_TRUE(s.command->behaviors.empty());
  ASSERT_EQ(x.history().size(), 3u);
  EXPECT_EQ(x.history()[0], "go: done at 12.0 s (position_reached: within 1.5 m)");
  EXPECT_EQ(x.history()[1], "hold: done at 22.0 s (10.0 s held)");
  // Done is final.
  EXPECT_FALSE(x.start(31.0).command);
  EXPECT_FALSE(x.event(31.0, Event::kDepthReached, "up").command);
}

TEST(Executor, ADeadlineOrAFailureTakesItsTransition) {
  Executor x(three_tasks());
  x.start(0.0);
  EXPECT_FALSE(x.tick(29.9).command);
  auto s = x.tick(30.0);  // go's 30 s deadline: on_timeout -> up
  ASSERT_EQ(s.ended.size(), 1u);
  EXPECT_EQ(s.ended[0].outcome, Outcome::kTimeout);
  EXPECT_EQ(s.command->task_id, "up");
  // The reactive layer's own timer counts as the deadline too; a failure event fails the task:
  // up's failure goes to abort, the mission failed, the command is surface alone.
  Executor y(three_tasks());
  y.start(0.0);
  s = y.event(5.0, Event::kTimeout, "go");
  EXPECT_EQ(s.ended[0].outcome, Outcome::kTimeout);
  s = y.event(6.0, Event::kBottleLow, "up", "air bottle at 40 bar");
  EXPECT_EQ(s.ended[0].outcome, Outcome::kFailed);
  EXPECT_EQ(y.state(), MissionState::kFailed);
  ASSERT_EQ(s.command->behaviors.size(), 1u);
  EXPECT_EQ(s.command->behaviors[0].name, "up");
}

TEST(Executor, PauseStopsTheTasksClockAndResumeGoesOn) {
  Executor x(three_tasks());
  x.start(0.0);
  x.event(2.0, Event::kPositionReached, "go");  // hold from 2 s, for 10 s
  auto s = x.pause(5.0);
  EXPECT_EQ(x.state(), MissionState::kPaused);
  ASSERT_TRUE(s.command);
  ASSERT_EQ(s.command->behaviors.size(), 1u);  // hold: the task's depth only
  EXPECT_EQ(s.command->behaviors[0].name, "depth");
  EXPECT_FALSE(x.tick(100.0).command);  // paused: no duration runs out
  EXPECT_FALSE(x.event(100.0, Event::kDepthReached, "hold").command);
  EXPECT_DOUBLE_EQ(x.task_elapsed_s(100.0), 3.0);
  s = x.resume(100.0);
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.command->task_id, "hold");
  EXPECT_FALSE(x.tick(106.9).command);  // 3 s before the pause + 6.9 after
  EXPECT_TRUE(x.tick(107.0).command);   // 10 s of its own clock
  // Pausing what is not running, or resuming what is not paused, does nothing.
  EXPECT_FALSE(x.resume(108.0).command);
  // Abort: surface alone, from running or paused.
  x.pause(109.0);
  s = x.abort(110.0, "operator");
  EXPECT_EQ(x.state(), MissionState::kAborted);
  ASSERT_EQ(s.command->behaviors.size(), 1u);
  EXPECT_EQ(s.command->behaviors[0].name, "up");
  EXPECT_FALSE(x.resume(111.0).command);
}

TEST(Executor, ANewPlanIsTakenAtTheNextTaskBoundaryNeverMidTask) {
  Executor x(three_tasks());
  x.start(0.0);
  Mission plan = three_tasks();
  plan.revision = 1;
  plan.tasks[1].duration_s = 2.0;  // a shorter hold
  plan.tasks[1].behaviors[0].params["depth_m"] = 4.0;
  x.offer(plan);
  // Mid-task nothing changes: still revision 0, go's command stands.
  EXPECT_EQ(x.mission().revision, 0u);
  EXPECT_FALSE(x.tick(1.0).command);
  // At the boundary the new plan is in force, and its hold is the one entered.
  auto s = x.event(3.0, Event::kPositionReached, "go");
  EXPECT_EQ(x.mission().revision, 1u);
  EXPECT_EQ(s.command->task_id, "hold");
  EXPECT_EQ(s.command->behaviors[0].params.at("depth_m"), 4.0);
  EXPECT_TRUE(x.tick(5.0).command);  // its 2 s
  // The ended task's transition is the new plan's: one that sends go straight to up.
  Executor z(three_tasks());
  z.start(0.0);
  Mission skip = three_tasks();
  skip.revision = 1;
  skip.tasks[0].on_done = "up";
  z.offer(skip);
  EXPECT_EQ(z.event(1.0, Event::kPositionReached, "go").command->task_id, "up");
  // A plan without the next task's id: its start task.
  Executor y(three_tasks());
  y.start(0.0);
  Mission other = three_tasks();
  other.tasks.erase(other.tasks.begin() + 1);  // no hold
  other.tasks[0].on_done = "up";
  other.start = "up";
  y.offer(other);
  s = y.event(1.0, Event::kPositionReached, "go");
  EXPECT_EQ(s.command->task_id, "up");
}

TEST(Executor, ProgressFollowsTheGoal) {
  Executor x(three_tasks());
  x.start(0.0);
  EXPECT_DOUBLE_EQ(x.progress(0.0, 0.0, 0.0, 0.0), 0.0);  // 10 m to go: the reference
  EXPECT_DOUBLE_EQ(x.progress(1.0, 7.5, 0.0, 1.0), 0.75);
  x.event(2.0, Event::kPositionReached, "go");
  EXPECT_DOUBLE_EQ(x.progress(7.0, 10.0, 0.0, 2.0), 0.5);  // hold: 5 of 10 s
}

Task waypoint(const std::string& id, double x, double y, bool free) {
  Task t;
  t.id = id;
  t.kind = TaskKind::kGoto;
  t.x_m = x, t.y_m = y, t.depth_m = 3.0;
  t.done_on = Event::kPositionReached;
  t.free = free;
  t.behaviors = {{"goto", 1.0, {{"x_m", x}, {"y_m", y}}}};
  return t;
}

// now -> free waypoints (in the file's order) -> home, linked by their done transitions.
Mission survey(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  Mission m;
  m.id = "survey";
  m.tasks.push_back(waypoint("now", 0.0, 0.0, false));
  for (std::size_t i = 0; i < n; ++i) m.tasks.push_back(waypoint("w" + std::to_string(i), coord(rng), coord(rng), true));
  m.tasks.push_back(waypoint("home", coord(rng), coord(rng), false));
  for (std::size_t i = 0; i + 1 < m.tasks.size(); ++i) m.tasks[i].on_done = m.tasks[i + 1].id;
  m.tasks.back().on_done = kEnd;
  m.start = "now";
  return m;
}

// A round island of radius 8 m at (10, 10): legs through it pay the penalty.
CostModel island() {
  CostModel c;
  c.penalty_m = 200.0;
  c.bottom_m = [](double x, double y) -> std::optional<double> { return std::hypot(x - 10.0, y - 10.0) < 8.0 ? -1.0 : 9.0; };
  return c;
}

// The brute-force optimum: every order of the free tasks between "now" and "home".
double brute_force(const Mission& m, const Point3& from, const CostModel& cost) {
  std::vector<Task> free(m.tasks.begin() + 1, m.tasks.end() - 1);
  std::vector<std::size_t> order(free.size());
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<Task> plan{m.tasks.front()};
    for (const auto i : order) plan.push_back(free[i]);
    plan.push_back(m.tasks.back());
    best = std::min(best, plan_cost(plan, from, cost));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// The chain of ids along the done transitions from the start.
std::vector<std::string> chain(const Mission& m) {
  std::vector<std::string> ids;
  for (const Task* t = m.find(m.start); t != nullptr && ids.size() <= m.tasks.size(); t = m.find(t->on_done)) ids.push_back(t->id);
  return ids;
}

// An acoustic mission: report every 15 s, a send task, then a wait for the peer's word.
Mission acoustic_mission() {
  Mission m;
  m.id = "rendezvous";
  m.report_to = "surface";
  m.report_period_s = 15.0;
  Task hold;
  hold.id = "hold";
  hold.kind = TaskKind::kHold;
  hold.duration_s = 40;
  hold.on_done = "say";
  Task say;
  say.id = "say";
  say.kind = TaskKind::kSend;
  say.peer = "bravo";
  say.text = "alpha at rendezvous";
  say.on_done = "wait";
  Task wait;
  wait.id = "wait";
  wait.kind = TaskKind::kWaitMessage;
  wait.peer = "bravo";
  wait.text = "at rendezvous";
  wait.timeout_s = 20;
  wait.on_done = kEnd;
  wait.on_timeout = "say";
  m.tasks = {hold, say, wait};
  m.start = "hold";
  return m;
}

TEST(Executor, TheReportIsDueAtTheStartAndEveryPeriodWhileRunning) {
  Executor x(acoustic_mission());
  EXPECT_FALSE(x.tick(0.0).report_due) << "not before the start";
  x.start(0.0);
  std::vector<double> due;
  for (int k = 0; k <= 400; ++k) {  // 10 Hz over 40 s, a pause from 20 to 25 s
    const double t = 0.1 * k;
    if (k == 200) x.pause(t);
    if (k == 250) x.resume(t);
    if (x.tick(t).report_due) due.push_back(t);
  }
  ASSERT_EQ(due.size(), 3u);
  EXPECT_NEAR(due[0], 0.0, 1e-9);
  EXPECT_NEAR(due[1], 15.0, 1e-9);
  EXPECT_NEAR(due[2], 30.0, 1e-9) << "on the mission's clock, not one tick late after each";
}

TEST(Executor, ASendTaskSendsOnEntryAndEndsAtTheNextTick) {
  Executor x(acoustic_mission());
  x.start(0.0);
  const auto s = x.tick(45.0);  // hold's 40 s over: into say
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.command->task_id, "say");
  ASSERT_EQ(s.sends.size(), 1u);
  EXPECT_EQ(s.sends[0].to, "bravo");
  EXPECT_EQ(s.sends[0].text, "alpha at rendezvous");
  const auto next = x.tick(45.1);
  ASSERT_EQ(next.ended.size(), 1u);
  EXPECT_EQ(next.ended[0].task, "say");
  EXPECT_EQ(x.current()->id, "wait");
  EXPECT_TRUE(next.sends.empty()) << "sent once";
}

TEST(Executor, AWaitEndsOnTheRightPeersWordHeardBeforeOrDuringIt) {
  {  // during: another modem's or another text changes nothing
    Executor x(acoustic_mission());
    x.start(0.0);
    x.tick(41.0);
    x.tick(41.1);
    ASSERT_EQ(x.current()->id, "wait");
    EXPECT_TRUE(x.message(42.0, "surface", "bravo at rendezvous").ended.empty());
    EXPECT_TRUE(x.message(42.5, "bravo", "POS 1.00 2.00 3.00").ended.empty());
    const auto s = x.message(43.0, "bravo", "bravo at rendezvous");
    ASSERT_EQ(s.ended.size(), 1u);
    EXPECT_EQ(x.state(), MissionState::kDone);
    EXPECT_EQ(x.history().back(), "wait: done at 43.0 s (message from bravo: bravo at rendezvous)");
  }
  {  // before: bravo was there first; the wait ends at its first tick
    Executor x(acoustic_mission());
    x.start(0.0);
    x.message(10.0, "bravo", "bravo at rendezvous");
    x.tick(41.0);
    x.tick(41.1);
    EXPECT_EQ(x.current()->id, "wait");
    const auto s = x.tick(41.2);
    ASSERT_EQ(s.ended.size(), 1u);
    EXPECT_EQ(x.state(), MissionState::kDone);
  }
  {  // never: after 20 s it says it again
    Executor x(acoustic_mission());
    x.start(0.0);
    x.tick(41.0);
    x.tick(41.1);
    const auto s = x.tick(61.1);
    ASSERT_TRUE(s.command);
    EXPECT_EQ(s.command->task_id, "say");
    ASSERT_EQ(s.sends.size(), 1u);
  }
}

TEST_F(MissionFile, AcousticTasksAndTheReportAreReadAndChecked) {
  const auto m = load_mission(write("mission: m\nreport: {to: surface, period_s: 15}\ntasks:\n"
                                    "  say: {kind: send, to: bravo, text: hello}\n"
                                    "  wait: {kind: wait_message, from: bravo, text: hi, depth_m: 2, timeout_s: 9}\n"));
  EXPECT_EQ(m.report_to, "surface");
  EXPECT_DOUBLE_EQ(m.report_period_s, 15.0);
  ASSERT_EQ(m.tasks.size(), 2u);
  EXPECT_EQ(m.tasks[0].kind, TaskKind::kSend);
  EXPECT_EQ(m.tasks[0].peer, "bravo");
  EXPECT_EQ(m.tasks[0].text, "hello");
  EXPECT_EQ(m.tasks[1].kind, TaskKind::kWaitMessage);
  EXPECT_EQ(m.tasks[1].text, "hi");
  ASSERT_EQ(m.tasks[1].behaviors.size(), 1u);
  EXPECT_EQ(m.tasks[1].behaviors[0].name, "depth") << "its depth held while it waits";
  EXPECT_NE(error_of("mission: m\nreport: {to: surface, period_s: 0.1}\ntasks:\n  h: {kind: surface}\n")
                .find(":2:"), std::string::npos);
  const std::string long_text(65, 'x');
  const std::string e = error_of("mission: m\ntasks:\n  say: {kind: send, to: b, text: " + long_text + "}\n");
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("text: must be 1-64 bytes"), std::string::npos) << e;
  EXPECT_NE(error_of("mission: m\ntasks:\n  w: {kind: wait_message}\n").find("from"), std::string::npos);
}

TEST(Planner, TheFreeTasksOrderIsTheBruteForceOptimumOnRandomInstances) {
  std::mt19937 rng(11);
  const CostModel cost = island();
  for (std::size_t n = 1; n <= 8; ++n) {
    for (int instance = 0; instance < (n <= 6 ? 20 : 4); ++instance) {
      const Mission m = survey(rng, n);
      const Point3 from{0.0, 0.0, 3.0};
      const Replan r = replan(m, "now", from, cost);
      const double optimum = brute_force(m, from, cost);
      ASSERT_NEAR(r.cost_m, optimum, 1e-6) << n << " tasks, instance " << instance;
      // A valid plan: every task once, from now to home, then the end; one revision more.
      const auto ids = chain(r.mission);
      ASSERT_EQ(ids.size(), n + 2);
      EXPECT_EQ(ids.front(), "now");
      EXPECT_EQ(ids.back(), "home");
      EXPECT_EQ(r.mission.find("home")->on_done, kEnd);
      EXPECT_EQ(r.mission.revision, m.revision + 1);
      std::vector<std::string> sorted = ids;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
    }
  }
}

TEST(Planner, AnAddedTaskGoesWhereItCostsLeastAndAFailedOneIsSkipped) {
  std::mt19937 rng(5);
  const CostModel cost = island();
  Mission m = survey(rng, 5);
  const Point3 from{0.0, 0.0, 3.0};
  const Replan added = replan(m, "now", from, cost, waypoint("extra", 30.0, -20.0, false));
  EXPECT_TRUE(added.mission.find("extra") && added.mission.find("extra")->free);
  EXPECT_NEAR(added.cost_m, brute_force([&] {
                Mission with = m;
                with.tasks.insert(with.tasks.end() - 1, waypoint("extra", 30.0, -20.0, true));
                return with;
              }(), from, cost), 1e-6);
  EXPECT_NE(added.reason.find("added extra"), std::string::npos) << added.reason;
  // The vehicle is on its way to the first free task; the third one after it fails: it is taken
  // out, whatever led to it leads past it, and the rest is re-ordered from where the vehicle is.
  const auto order = chain(added.mission);
  ASSERT_EQ(order.size(), 8u);
  const std::string current = order[1], bad = order[3];
  const Point3 there{20.0, 5.0, 3.0};
  const Replan r = replan(added.mission, current, there, cost, std::nullopt, bad);
  EXPECT_EQ(r.mission.find(bad), nullptr);
  EXPECT_NE(r.reason.find("skipped " + bad + " (failed)"), std::string::npos) << r.reason;
  EXPECT_EQ(r.mission.revision, added.mission.revision + 1);
  Mission from_current = r.mission;
  from_current.start = current;
  const auto ids = chain(from_current);
  EXPECT_EQ(std::find(ids.begin(), ids.end(), bad), ids.end());
  EXPECT_EQ(ids.back(), "home");
  EXPECT_EQ(ids.size(), 6u);  // the current one, the 4 other free ones after it, home
  for (const auto& t : r.mission.tasks) {
    EXPECT_NE(t.on_done, bad);
    EXPECT_NE(t.on_failed, bad);
  }
  // And the executor runs the new plan to its end.
  Executor x(from_current);
  x.start(0.0);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    ASSERT_NE(x.current(), nullptr);
    x.event(1.0 + k, Event::kPositionReached, x.current()->id);
  }
  EXPECT_EQ(x.state(), MissionState::kDone);
}

TEST(Planner, ALegThroughTheTerrainPaysThePenalty) {
  const CostModel cost = island();
  EXPECT_NEAR(cost.leg({0, 0, 3}, {0, 30, 3}), 30.0, 1e-9);           // south of the island
  EXPECT_NEAR(cost.leg({0, 10, 3}, {20, 10, 3}), 20.0 + 200.0, 1e-9);  // across it
  EXPECT_NEAR(CostModel{}.leg({0, 10, 3}, {20, 10, 3}), 20.0, 1e-9);   // no world: straight
}

}  // namespace
}  // namespace devre::execution_core
