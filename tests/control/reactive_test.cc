// The reactive layer end to end, in lockstep (tests/data/scenarios/reactive_goto.yaml): only
// the reactive component above the low level, with keep_depth (3 m) and go_to_point (25, 15) at
// 1 m/s within 1 m. From track.csv: the navigation position ends within the radius of the goal
// and so does the true one (the vehicle coasts to rest once there; the dead reckoning's error
// over 30 m is a few decimetres), and the depth is held; from events.csv, each monitor fires
// once, at the right moment.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "eventually.h"
#include "lockstep_run.h"
#include "process.h"
#include "scenario_host.h"
#include "devre/image/png.h"

namespace devre {
namespace {

// A CSV file the track log left: the header's names and the rows (a quoted field may hold commas).
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error("no column " + name);
    return static_cast<std::size_t>(it - names.begin());
  }
  double num(std::size_t row, const std::string& name) const { return std::stod(rows[row][col(name)]); }
  bool has(std::size_t row, const std::string& name) const { return !rows[row][col(name)].empty(); }
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) f.emplace_back();
    else f.back() += c;
  }
  return f;
}

Table read_table(const std::filesystem::path& file) {
  Table t;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("empty " + file.string());
  t.names = split_csv(line);
  while (std::getline(in, line)) {
    t.rows.push_back(split_csv(line));
    t.rows.back().resize(t.names.size());
  }
  return t;
}

test::Result run_lockstep(const std::string& scenario) {
  return test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/" + scenario, "--domain", test::domain(),
                    "--clock", "lockstep"},
                   std::chrono::seconds(120));
}

// The first time (from t_after on) a behaviour's row in behaviors.csv shows `enabled`.
double first_status(const Table& b, const std::string& name, bool enabled, double t_after) {
  for (std::size_t i = 0; i < b.rows.size(); ++i) {
    if (b.rows[i][b.col("name")] == name && (b.num(i, "enabled") != 0) == enabled && b.num(i, "t_s") >= t_after) return b.num(i, "t_s");
  }
  return -1.0;
}

// Horizontal distance from (x, y) to the pier of worlds/dock.yaml (x 39..44, y 12..31).
double to_pier(double x, double y) { return std::hypot(std::max({39.0 - x, 0.0, x - 44.0}), std::max({12.0 - y, 0.0, y - 31.0})); }

TEST(Reactive, GoToPointEndsWithinItsRadiusWhileKeepDepthHoldsThreeMetres) {
  const auto out = std::filesystem::current_path() / "out/reactive_goto";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/reactive_goto.yaml",
                            "--domain", test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "track.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("t_s,nav_x_m,nav_y_m,nav_depth_m", 0), 0u) << line;
  struct Row {
    double t, nav_x, nav_y, true_x, true_y, true_depth;
  };
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    if (f.size() < 10 || f[7].empty()) continue;
    rows.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[7]), std::stod(f[8]), std::stod(f[9])});
  }
  ASSERT_GT(rows.size(), 1000u);
  // The monitors: each goal's event once, within one reactive period (0.1 s) of the first
  // navigation sample that met it.
  std::ifstream events(out / "events.csv");
  std::getline(events, line);
  ASSERT_EQ(line, "t_s,kind,task_id,detail");
  std::map<int, std::vector<double>> at;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    at[std::stoi(line.substr(c1 + 1, c2 - c1 - 1))].push_back(std::stod(line.substr(0, c1)));
  }
  ASSERT_EQ(at[mission::EVENT_POSITION_REACHED].size(), 1u);
  ASSERT_EQ(at[mission::EVENT_DEPTH_REACHED].size(), 1u);
  // "At the right moment": not before the navigation estimate first met the goal, and at most one
  // reactive period (0.1 s, plus the 0.05 s between navigation samples) after it met it for good
  // (every sample of the next 0.2 s: the estimate's noise can graze a threshold it then leaves).
  std::ifstream track(out / "track.csv");
  std::getline(track, line);
  std::vector<std::array<double, 4>> nav;  // t, x, y, depth
  while (std::getline(track, line)) {
    std::stringstream s(line);
    std::string x;
    std::array<double, 4> f{};
    for (int i = 0; i < 4 && std::getline(s, x, ','); ++i) f[static_cast<std::size_t>(i)] = std::stod(x);
    nav.push_back(f);
  }
  const auto first_and_steady = [&](auto&& met) {
    double first = -1, steady = -1;
    for (std::size_t i = 0; i < nav.size() && steady < 0; ++i) {
      if (!met(nav[i])) continue;
      if (first < 0) first = nav[i][0];
      bool holds = true;
      for (std::size_t j = i; j < nav.size() && nav[j][0] <= nav[i][0] + 0.2; ++j) holds = holds && met(nav[j]);
      if (holds) steady = nav[i][0];
    }
    return std::pair{first, steady};
  };
  const auto [first_there, steady_there] =
      first_and_steady([](const auto& f) { return std::hypot(f[1] - 25.0, f[2] - 15.0) <= 1.0; });
  const auto [first_deep, steady_deep] = first_and_steady([](const auto& f) { return std::abs(f[3] - 3.0) <= 0.3; });
  std::printf("position reached at %.2f s (first within 1 m at %.2f s, for good at %.2f s), depth at %.2f s (%.2f s, %.2f s)\n",
              at[mission::EVENT_POSITION_REACHED][0], first_there, steady_there, at[mission::EVENT_DEPTH_REACHED][0], first_deep,
              steady_deep);
  EXPECT_GE(at[mission::EVENT_POSITION_REACHED][0], first_there);
  EXPECT_LE(at[mission::EVENT_POSITION_REACHED][0], steady_there + 0.15 + 1e-6);
  EXPECT_GE(at[mission::EVENT_DEPTH_REACHED][0], first_deep);
  EXPECT_LE(at[mission::EVENT_DEPTH_REACHED][0], steady_deep + 0.15 + 1e-6);
  const Row& end = rows.back();
  const double nav_miss = std::hypot(end.nav_x - 25.0, end.nav_y - 15.0);
  const double true_miss = std::hypot(end.true_x - 25.0, end.true_y - 15.0);
  std::printf("end: navigation %.2f m, truth %.2f m from the goal\n", nav_miss, true_miss);
  EXPECT_LE(nav_miss, 1.0);
  EXPECT_LE(true_miss, 1.0);
  double worst_depth = 0;
  for (const auto& row : rows) {
    if (row.t > 20.0) worst_depth = std::max(worst_depth, std::abs(row.true_depth - 3.0));
  }
  EXPECT_LE(worst_depth, 0.3);
}

// An event handler (tests/data/scenarios/reactive_surface.yaml): once go-to-point raises
// position reached, surface (dominant) takes over and keep-depth and go-to-point stop. The
// vehicle then comes up: the set point rises a metre ahead of it at a time and the depth loop
// (at most 0.65 m/s in heave) follows, so 3 m take well under 15 s; surface raises its own
// event once.
TEST(Reactive, OnPositionReachedTheHandlerSurfacesTheVehicle) {
  const auto out = std::filesystem::current_path() / "out/reactive_surface";
  std::filesystem::remove_all(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", std::string(DEVRE_SOURCE_DIR) + "/tests/data/scenarios/reactive_surface.yaml",
                            "--domain", test::domain(), "--clock", "lockstep"},
                           std::chrono::seconds(60));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream events(out / "events.csv");
  std::string line;
  std::getline(events, line);
  std::vector<std::pair<int, double>> seen;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    seen.emplace_back(std::stoi(line.substr(c1 + 1, c2 - c1 - 1)), std::stod(line.substr(0, c1)));
  }
  // keep_depth at 3 m, then go_to_point, then surface: three events, in that order.
  ASSERT_EQ(seen.size(), 3u) << r.err;
  EXPECT_EQ(seen[0].first, mission::EVENT_DEPTH_REACHED);
  EXPECT_EQ(seen[1].first, mission::EVENT_POSITION_REACHED);
  EXPECT_EQ(seen[2].first, mission::EVENT_DEPTH_REACHED);
  const double there = seen[1].second, surfaced = seen[2].second;
  std::printf("position reached at %.2f s, surfaced at %.2f s\n", there, surfaced);
  EXPECT_GT(surfaced, there);
  EXPECT_LT(surfaced - there, 15.0);
  // And it stays up: from the surface event on, the true depth of the hull's centre stays near
  // its waterline, 0.447 m (the top at the surface: vehicle_model_test). It arrives there at up to
  // the depth loop's 0.65 m/s of heave, into the waterline's spring k = B / H on the heave mass
  // m + Z_wdot, lightly damped: it bobs by at most 0.65 sqrt(227 / 1640) = 0.24 m about it, and
  // never leaves the water.
  std::ifstream track(out / "track.csv");
  std::getline(track, line);
  double deepest = -1e9, highest = 1e9;
  while (std::getline(track, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() > 9 && !f[9].empty() && std::stod(f[0]) > surfaced) {
      deepest = std::max(deepest, std::stod(f[9]));
      highest = std::min(highest, std::stod(f[9]));
    }
  }
  std::printf("after surfacing: true depth between %.3f and %.3f m\n", highest, deepest);
  EXPECT_LE(deepest, 0.447 + 0.65 * std::sqrt(227.0 / 1640.0));
  EXPECT_GE(highest, 0.0);
}

// Wall following (scenarios/virtual_wall.yaml, the shipped scenario): the pier on port at a 3 m
// standoff. Along the pier's long south side (x = 39) the true track holds x = 36 within 0.5 m
// once the corner before it is behind (from y = 18, 6 m past the corner's end: the corner's own
// circle widens by the heading loop's lag and the approach takes a few metres to settle), on
// every pass; the vehicle goes round the pier (a full turn of heading, anticlockwise) and never
// touches it (the mooring piles 2.3 m off the north wall are echoes too: round the pier's north-west
// corner the behaviour circles the last pile, 2 m from the pier's end, and cuts inside the
// standoff there, to 1.6 m in the worst of four seeds tried); the map and the track are left as PNG.
TEST(Reactive, WallFollowingHoldsItsStandoffAlongThePiersLongSide) {
  const auto out = std::filesystem::current_path() / "out/virtual_wall";
  std::filesystem::remove_all(out);
  const auto r = run_lockstep("scenarios/virtual_wall.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(out / "track.csv");
  ASSERT_GT(t.rows.size(), 2000u);
  int passes = 0;
  bool on_side = false;
  double worst = 0.0, turned_deg = 0.0, previous_heading = t.num(0, "true_heading_deg"), closest = 1e9;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (!t.has(i, "true_x_m")) continue;
    const double x = t.num(i, "true_x_m"), y = t.num(i, "true_y_m"), h = t.num(i, "true_heading_deg");
    turned_deg += std::remainder(h - previous_heading, 360.0);
    previous_heading = h;
    closest = std::min(closest, to_pier(x, y));
    const bool side = x < 39.0 && x > 33.0 && y >= 18.0 && y <= 29.0 && std::abs(std::remainder(h - 90.0, 360.0)) < 45.0;
    if (side) worst = std::max(worst, std::abs((39.0 - x) - 3.0));
    if (side && !on_side) ++passes;
    on_side = side;
  }
  std::printf("%d passes along the south side, worst standoff error %.2f m; turned %.0f deg; closest to the pier %.2f m\n",
              passes, worst, turned_deg, closest);
  EXPECT_GE(passes, 2);
  EXPECT_LE(worst, 0.5);
  EXPECT_LE(turned_deg, -360.0);  // anticlockwise: the heading decreases
  EXPECT_GE(closest, 1.0);
  for (const char* png : {"track.png", "local_map.png"}) {
    const auto img = image::read_png(out / png);
    EXPECT_GT(img.cols, 100) << png;
  }
}

// Avoid obstacle (tests/data/scenarios/reactive_avoid.yaml): sent to a point behind the pier, the
// vehicle never comes closer than the behaviour's 3 m to it. The obstacle monitor fires when the
// forward sonar first sees the pier within 7 m (its true axial distance then is 7 m within the
// sonar's noise and one cycle's run at 1 m/s), and its handler's reaction, avoid enabled, shows
// on control/behavior_status from the next cycle; the goal is still reached.
TEST(Reactive, AvoidObstacleNeverComesCloserThanItsDistanceToThePier) {
  const auto out = std::filesystem::current_path() / "out/reactive_avoid";
  std::filesystem::remove_all(out);
  const auto r = run_lockstep("tests/data/scenarios/reactive_avoid.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(out / "track.csv");
  double closest = 1e9;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.has(i, "true_x_m")) closest = std::min(closest, to_pier(t.num(i, "true_x_m"), t.num(i, "true_y_m")));
  }
  const Table ev = read_table(out / "events.csv");
  double obstacle = -1, reached = -1;
  for (std::size_t i = 0; i < ev.rows.size(); ++i) {
    const int kind = static_cast<int>(ev.num(i, "kind"));
    if (kind == mission::EVENT_OBSTACLE && obstacle < 0) obstacle = ev.num(i, "t_s");
    if (kind == mission::EVENT_POSITION_REACHED) reached = ev.num(i, "t_s");
  }
  ASSERT_GT(obstacle, 0.0);
  // The true axial distance from the bow transducer (0.65 m ahead) to the pier's south wall then.
  double axial = -1;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.has(i, "true_x_m") && t.num(i, "t_s") >= obstacle) {
      const double psi = t.num(i, "true_heading_deg") * M_PI / 180.0;
      axial = (39.0 - t.num(i, "true_x_m") - 0.65 * std::cos(psi)) / std::cos(psi);
      break;
    }
  }
  const Table b = read_table(out / "behaviors.csv");
  const double avoid_on = first_status(b, "avoid", true, 0.0);
  std::printf("closest to the pier %.2f m; obstacle at %.1f s, %.2f m ahead; avoid on at %.1f s; goal at %.1f s\n", closest,
              obstacle, axial, avoid_on, reached);
  EXPECT_GE(closest, 3.0);
  EXPECT_NEAR(axial, 7.0, 3 * 0.057 + 0.1 + 0.05);
  EXPECT_NEAR(avoid_on, obstacle + 0.1, 1e-6);
  EXPECT_GT(reached, obstacle);
}

// Monitors, a timer and their handlers (tests/data/scenarios/reactive_monitors.yaml): each fires
// once, at the right moment, and its reaction shows on control/behavior_status at the next cycle.
TEST(Reactive, MonitorsAndTimersFireOnceAndTheirHandlersReact) {
  const auto out = std::filesystem::current_path() / "out/reactive_monitors";
  std::filesystem::remove_all(out);
  const auto r = run_lockstep("tests/data/scenarios/reactive_monitors.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table ev = read_table(out / "events.csv");
  std::map<int, std::vector<double>> at;
  for (std::size_t i = 0; i < ev.rows.size(); ++i) at[static_cast<int>(ev.num(i, "kind"))].push_back(ev.num(i, "t_s"));
  ASSERT_EQ(at[mission::EVENT_BOTTLE_LOW].size(), 1u);
  ASSERT_EQ(at[mission::EVENT_TIMEOUT].size(), 1u);
  ASSERT_EQ(at[mission::EVENT_SENSOR_STALE].size(), 1u);
  const Table b = read_table(out / "behaviors.csv");
  const Table t = read_table(out / "track.csv");
  // Bottle: 199.8 bar less 5 x the outside pressure rise (rho g = 0.10055 bar/m): below 198.5 bar
  // from 2.585 m of depth; the bottle sensor reads at 1 Hz, so the event comes within 1 s (and a
  // cycle) after the true depth passes it.
  double deep = -1;
  for (std::size_t i = 0; i < t.rows.size() && deep < 0; ++i) {
    if (t.has(i, "true_depth_m") && t.num(i, "true_depth_m") >= 1.3 / (5 * 1025 * 9.81e-5)) deep = t.num(i, "t_s");
  }
  const double low = at[mission::EVENT_BOTTLE_LOW][0];
  EXPECT_GE(low, deep - 0.1);
  EXPECT_LE(low, deep + 1.0 + 0.1 + 1e-6);
  EXPECT_NEAR(first_status(b, "up", true, 0.0), low + 0.1, 1e-6);     // surface takes over
  EXPECT_NEAR(first_status(b, "depth", false, 0.0), low + 0.1, 1e-6);
  // Timer: 12 s after go_to_point's first cycle.
  const double timeout = at[mission::EVENT_TIMEOUT][0];
  EXPECT_NEAR(timeout, first_status(b, "goto", true, 0.0) + 12.0, 1e-6);
  EXPECT_NEAR(first_status(b, "goto", false, 0.0), timeout + 0.1, 1e-6);
  EXPECT_NEAR(first_status(b, "turn", true, 0.0), timeout + 0.1, 1e-6);
  // Stale sonar: switched off at 20 s, its last reading at most one period (0.1 s) before; stale
  // 1 s after that.
  const double stale = at[mission::EVENT_SENSOR_STALE][0];
  EXPECT_GT(stale, 20.0 + 1.0 - 0.1);
  EXPECT_LE(stale, 20.0 + 1.0 + 0.2 + 1e-6);
  EXPECT_NEAR(first_status(b, "turn", false, timeout + 0.2), stale + 0.1, 1e-6);
}

// The vehicle meets the world (tests/data/scenarios/contact_pier.yaml): driven north into the
// pier's south face (x = 39) at 1 m/s, the dynamics stop its bow there (its centre 0.65 m short of
// the face, within one step's travel) and report the contact; it stays pressed against it.
TEST(Reactive, AVehicleDrivenIntoThePierStopsAtItsFaceAndTheContactIsReported) {
  const auto out = std::filesystem::current_path() / "out/contact_pier";
  std::filesystem::remove_all(out);
  const auto r = run_lockstep("tests/data/scenarios/contact_pier.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("dynamics: contact 1 with the wall at (38.3"), std::string::npos) << r.err;
  const Table t = read_table(out / "track.csv");
  double furthest = -1e9;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.has(i, "true_x_m")) furthest = std::max(furthest, t.num(i, "true_x_m"));
  }
  const double face = 39.0 - 0.65;  // the bow's corners at the face
  std::printf("furthest north %.3f m (the face reached at %.2f m)\n", furthest, face);
  EXPECT_LE(furthest, face + 1.0 * 0.01 + 1e-3);
  EXPECT_GE(t.num(t.rows.size() - 1, "true_x_m"), face - 0.1);
}

// Over a real bus, in lockstep scenario time: the reactive component fed a navigation estimate
// at 50 Hz by the test's probe (at the origin, heading north, at 3 m), commanded over
// control/behaviors; bad commands are rejected and counted and change nothing.
constexpr const char* kReactiveNode = "tests/data/scenarios/reactive_node.yaml";

control::BehaviorActivation activation(const std::string& name, bool enabled, std::vector<std::pair<std::string, double>> params = {}) {
  control::BehaviorActivation a;
  a.name(name);
  a.enabled(enabled);
  a.priority(1.0);
  for (const auto& [k, v] : params) {
    common::Parameter p;
    p.key(k);
    p.value(v);
    a.parameters().push_back(p);
  }
  return a;
}

// The set points the probe received, with the scenario time of the step that took them.
struct Setpoints {
  void take(const Context& ctx, Reader<control::Setpoint>& in) {
    for (auto& s : in.take()) seen.emplace_back(ctx.now_ns(), std::move(s));
  }
  // The newest one received by scenario time t_s.
  std::optional<control::Setpoint> at(double t_s) const {
    std::optional<control::Setpoint> out;
    for (const auto& [ns, s] : seen) {
      if (ns <= s_to_ns(t_s)) out = s;
    }
    return out;
  }
  std::vector<std::pair<std::int64_t, control::Setpoint>> seen;
};

void write_nav(Writer<nav::NavState>& out) {
  nav::NavState n;
  n.depth_m(3.0);
  out.write(n);
}

bool heading_alone(const std::optional<control::Setpoint>& s) {  // keep_heading 90 from heading 0:
  // a hard turn (at most 45 deg ahead of the heading per set point), nothing on surge or depth
  return s && s->heading_active() && std::abs(s->heading_deg() - 45.0) < 1e-9 && !s->surge_active() && !s->depth_active();
}

// 0.5 s as configured; then go_to_point on with a goal 10 deg to starboard; at 1, 1.2 and 1.4 s
// three bad commands (an unknown behaviour, an unknown parameter, a NaN: refused by the validated
// read itself); the run ends at 2 s.
TEST(ReactiveNode, CommandsSwitchBehavioursAndBadOnesChangeNothing) {
  test::LockstepRun run(kReactiveNode, 0.2);
  Writer<nav::NavState> nav;
  Writer<control::BehaviorCommand> commands;
  Reader<control::Setpoint> setpoints_in;
  Setpoints setpoints;
  control::BehaviorCommand go, unknown, param, nan;
  go.behaviors().push_back(activation("goto", true, {{"x_m", 50.0}, {"y_m", 50.0 * std::tan(10.0 * M_PI / 180.0)}}));
  unknown.behaviors().push_back(activation("wall", true));
  param.behaviors().push_back(activation("heading", true, {{"depth_m", 2.0}}));
  nan.behaviors().push_back(activation("goto", true, {{"x_m", std::numeric_limits<double>::quiet_NaN()}}));
  run.probe(
      50.0,
      [&](Context& ctx) {
        nav = ctx.bus().writer(topics::kNavState, {common::SOURCE_VIRTUAL, "navigation"});
        commands = ctx.bus().writer(topics::kBehaviors, {common::SOURCE_REAL, "console"});
        setpoints_in = ctx.bus().reader(topics::kSetpoint, 256);
      },
      [&](Context& ctx, std::uint64_t k) {
        write_nav(nav);
        setpoints.take(ctx, setpoints_in);
        if (k == 25) commands.write(go);
        if (k == 50) commands.write(unknown);
        if (k == 60) commands.write(param);
        if (k == 70) commands.write(nan);
      });
  ASSERT_TRUE(run.run(2.0));
  EXPECT_TRUE(heading_alone(setpoints.at(0.5)));
  const auto turn = setpoints.at(1.0);
  ASSERT_TRUE(turn.has_value());
  EXPECT_TRUE(turn->surge_active());
  EXPECT_TRUE(turn->heading_active());
  EXPECT_NEAR(turn->heading_deg(), 10.0, 1e-6) << "turn = bearing error";
  // Each bad command rejected whole and counted; the configuration in force stayed.
  EXPECT_EQ(run.health("reactive").rejected(), 3u) << run.health("reactive").last_reject();
  for (const auto& [ns, s] : setpoints.seen) {
    if (ns > s_to_ns(1.0)) {
      EXPECT_TRUE(s.surge_active() && std::abs(s.heading_deg() - 10.0) < 1e-6) << ns_to_s(ns);
    }
  }
}

// Teleoperation pass-through and the navigation-stale monitor, in lockstep scenario time: while
// the operator holds the deadman the joystick's set point wins (dominant); released, or silent
// longer than 0.3 s, the other behaviours decide again. Navigation falling silent raises
// EVENT_SENSOR_STALE once, and the set points stop.
//   0-0.5 s nav only; 0.5-1 s the stick held; 1-1.5 s released; 1.5-2 s held; from 2 s the
//   console silent; from 2.6 s navigation silent; the run ends at 4.5 s.
TEST(ReactiveNode, TheJoystickWinsWhileItsDeadmanIsHeldAndSilentNavigationIsAnEvent) {
  test::LockstepRun run(kReactiveNode, 0.2);
  Writer<nav::NavState> nav;
  Writer<control::Teleop> teleop;
  Reader<control::Setpoint> setpoints_in;
  Reader<mission::MissionEvent> events_in;
  Setpoints setpoints;
  std::vector<std::pair<std::int64_t, mission::MissionEvent>> stale;
  run.probe(
      50.0,
      [&](Context& ctx) {
        nav = ctx.bus().writer(topics::kNavState, {common::SOURCE_VIRTUAL, "navigation"});
        teleop = ctx.bus().writer(topics::kTeleop, {common::SOURCE_REAL, "console"});
        setpoints_in = ctx.bus().reader(topics::kSetpoint, 256);
        events_in = ctx.bus().reader(topics::kMissionEvents, 64);
      },
      [&](Context& ctx, std::uint64_t k) {
        if (k < 130) write_nav(nav);
        if (k >= 25 && k < 100) {
          control::Teleop t;
          t.deadman(k < 50 || k >= 75);
          t.surge(0.5);
          t.yaw(0.5);
          teleop.write(t);
        }
        setpoints.take(ctx, setpoints_in);
        for (auto& e : events_in.take()) {
          if (e.kind() == mission::EVENT_SENSOR_STALE) stale.emplace_back(ctx.now_ns(), std::move(e));
        }
      });
  ASSERT_TRUE(run.run(4.5));
  const auto joystick = [](const std::optional<control::Setpoint>& s) {  // 1.2 m/s x 0.5, 30 deg x 0.5, dive 0
    return s && s->surge_active() && std::abs(s->surge_mps() - 0.6) < 1e-9 && std::abs(s->heading_deg() - 15.0) < 1e-9 &&
           s->depth_active() && std::abs(s->depth_m() - 3.0) < 1e-9;
  };
  EXPECT_TRUE(heading_alone(setpoints.at(0.5)));
  EXPECT_TRUE(joystick(setpoints.at(1.0)));
  EXPECT_TRUE(heading_alone(setpoints.at(1.5))) << "deadman released";
  EXPECT_TRUE(joystick(setpoints.at(2.0)));
  EXPECT_TRUE(heading_alone(setpoints.at(2.6))) << "the console stopped sending 0.6 s ago";

  ASSERT_EQ(stale.size(), 1u) << "one event, not repeated";
  EXPECT_NE(stale[0].second.detail().find("nav/state silent"), std::string::npos) << stale[0].second.detail();
  // No set point from a stale estimate: none received a reactive period after the event.
  for (const auto& [ns, s] : setpoints.seen) EXPECT_LE(ns, stale[0].first + 50'000'000) << ns_to_s(ns);
}

}  // namespace
}  // namespace devre
