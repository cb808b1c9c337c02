#include "execution/mission.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "devre/behaviors.h"
#include "devre/runtime/config.h"

namespace devre::execution_core {
namespace {

// A task's depth below the vehicle's rating ("" when it is not).
std::string too_deep(const Task& t, const MissionChecks& checks) {
  if (!checks.max_depth_m || !std::isfinite(t.depth_m) || t.depth_m <= *checks.max_depth_m) return "";
  return "below the vehicle's maximum operating depth: " + format_number(t.depth_m) + " m > " +
         format_number(*checks.max_depth_m) + " m (" + checks.max_depth_from + ")";
}
// A waypoint inside the world's terrain ("" when it is not); without a depth, at the surface.
std::string in_terrain(const Task& t, const MissionChecks& checks) {
  if (!checks.inside_terrain || !std::isfinite(t.x_m) || !std::isfinite(t.y_m)) return "";
  const double z = std::isfinite(t.depth_m) ? t.depth_m : 0.0;
  return checks.inside_terrain(t.x_m, t.y_m, z) ? "the waypoint is inside the world's terrain" : "";
}

const std::map<std::string, TaskKind>& kinds() {
  static const std::map<std::string, TaskKind> k{
      {"goto", TaskKind::kGoto}, {"dive", TaskKind::kDive}, {"surface", TaskKind::kSurface},
      {"circumnavigate", TaskKind::kCircumnavigate}, {"hold", TaskKind::kHold}, {"teleop", TaskKind::kTeleop},
      {"behaviors", TaskKind::kBehaviors}, {"send", TaskKind::kSend}, {"wait_message", TaskKind::kWaitMessage}};
  return k;
}

const std::map<std::string, Event>& events() {
  static const std::map<std::string, Event> e{
      {"position_reached", Event::kPositionReached}, {"depth_reached", Event::kDepthReached}, {"timeout", Event::kTimeout},
      {"obstacle", Event::kObstacle}, {"sensor_stale", Event::kSensorStale}, {"bottle_low", Event::kBottleLow},
      {"operator", Event::kOperator}};
  return e;
}

// The roles a mission uses in the reactive layer, with the behaviour kind each must be.
const std::map<std::string, std::pair<std::string, std::string>>& roles() {  // role -> {default name, kind}
  static const std::map<std::string, std::pair<std::string, std::string>> r{
      {"goto", {"goto", "go_to_point"}}, {"depth", {"depth", "keep_depth"}}, {"wall", {"wall", "follow_wall"}},
      {"avoid", {"avoid", "avoid_obstacle"}}, {"surface", {"up", "surface"}}, {"teleop", {"joystick", "teleop"}}};
  return r;
}

std::vector<std::string> keys_of(TaskKind kind) {
  std::vector<std::string> k{"kind", "timeout_s", "on"};
  const auto add = [&](std::initializer_list<const char*> more) { k.insert(k.end(), more.begin(), more.end()); };
  switch (kind) {
    case TaskKind::kGoto: add({"x_m", "y_m", "depth_m", "speed_mps", "tolerance_m", "free"}); break;
    case TaskKind::kDive: add({"depth_m", "tolerance_m"}); break;
    case TaskKind::kSurface: break;
    case TaskKind::kCircumnavigate: add({"side", "standoff_m", "depth_m", "speed_mps", "x_m", "y_m", "tolerance_m", "duration_s"}); break;
    case TaskKind::kHold: add({"depth_m", "duration_s"}); break;
    case TaskKind::kTeleop: add({"depth_m", "duration_s"}); break;
    case TaskKind::kBehaviors: add({"behaviors", "until", "duration_s"}); break;
    case TaskKind::kSend: add({"to", "text"}); break;
    case TaskKind::kWaitMessage: add({"from", "text", "depth_m"}); break;
  }
  return k;
}

}  // namespace

const char* to_string(TaskKind kind) {
  for (const auto& [name, k] : kinds()) {
    if (k == kind) return name.c_str();
  }
  return "?";
}

const char* to_string(Event event) {
  for (const auto& [name, e] : events()) {
    if (e == event) return name.c_str();
  }
  return "?";
}

const Task* Mission::find(const std::string& task_id) const {
  const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.id == task_id; });
  return it == tasks.end() ? nullptr : &*it;
}

Mission load_mission(const std::filesystem::path& file, const MissionChecks& checks) {
  return read_mission(ConfigNode::load_file(file), checks);
}

Mission read_mission(const ConfigNode& root, const MissionChecks& checks) {
  root.allow_keys({"mission", "start", "names", "avoid_distance_m", "fail_on", "tasks", "report"});
  Mission m;
  m.id = root.string("mission");
  std::map<std::string, std::string> name;  // role -> behaviour instance
  for (const auto& [role, def] : roles()) name[role] = def.first;
  if (auto n = root.find("names")) {
    std::vector<std::string> allowed;
    for (const auto& [role, def] : roles()) allowed.push_back(role);
    n->allow_keys(allowed);
    for (const auto& [role, def] : roles()) name[role] = n->string_or(role, def.first);
  }
  m.depth_behavior = name.at("depth");
  m.surface_behavior = name.at("surface");
  std::optional<double> avoid_m;
  if (root.has("avoid_distance_m")) avoid_m = root.number("avoid_distance_m", Range::positive());
  if (root.has("fail_on")) {
    m.fail_on.clear();
    for (const auto& item : root.child("fail_on").items()) {
      const auto it = events().find(item.as_string());
      if (it == events().end()) item.fail("", "unknown event '" + item.as_string() + "'");
      m.fail_on.insert(it->second);
    }
  }
  if (auto r = root.find("report")) {
    r->allow_keys({"to", "period_s", "offset_s"});
    m.report_to = r->string("to");
    if (m.report_to.empty()) r->fail("to", "must name a modem");
    m.report_period_s = r->number("period_s", Range::between(1.0, 86400.0));
    m.report_offset_s = r->number_or("offset_s", 0.0, Range::between(0.0, m.report_period_s));
  }
  // A role used by a task must be a behaviour of that kind in the reactive layer.
  const auto use = [&](const ConfigNode& at, const std::string& role) {
    const std::string& n = name.at(role);
    if (checks.known_behaviors) {
      const auto it = checks.known_behaviors->find(n);
      const std::string& kind = roles().at(role).second;
      if (it == checks.known_behaviors->end()) at.fail("kind", "needs a " + kind + " behaviour '" + n + "' in the reactive layer");
      if (it->second != kind) at.fail("kind", "behaviour '" + n + "' is a " + it->second + ", not a " + kind);
    }
    return n;
  };
  const ConfigNode tasks = root.child("tasks");
  const auto entries = tasks.entries();
  if (entries.empty()) tasks.fail("", "a mission needs at least one task");
  std::vector<ConfigNode> nodes;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& id = entries[i].first;
    const ConfigNode& s = entries[i].second;  // named, not bound: the lambdas below capture it
    if (id == kEnd || id == kAbort) s.fail("", "'" + id + "' is a transition target, not a task id");
    Task t;
    t.id = id;
    t.kind = s.entry("kind", kinds(), "task kind")->second;
    s.allow_keys(keys_of(t.kind));
    t.timeout_s = s.number_or("timeout_s", 0.0, Range::between(0.0, 1e9));
    // Each value is a behaviour parameter of the contract (devre/behaviors.h): its key, its range.
    using namespace behaviors::key;
    const auto range = [](const char* key) { return behaviors::param(key)->range; };
    const auto with_avoid = [&] {
      if (avoid_m) t.behaviors.push_back({use(s, "avoid"), 1.0, {{kDistance, *avoid_m}}});
    };
    switch (t.kind) {
      case TaskKind::kGoto:
        t.x_m = s.number(kX, range(kX));
        t.y_m = s.number(kY, range(kY));
        t.depth_m = s.number(kDepth, range(kDepth));
        t.speed_mps = s.number_or(kSpeed, 1.0, range(kSpeed));
        t.tolerance_m = s.number_or(kTolerance, 1.5, range(kRadius));
        t.done_on = Event::kPositionReached;
        t.free = s.boolean_or("free", false);
        t.behaviors.push_back(goto_activation(use(s, "goto"), t));
        with_avoid();
        break;
      case TaskKind::kDive:
        t.depth_m = s.number(kDepth, range(kDepth));
        t.tolerance_m = s.number_or(kTolerance, 0.3, range(kTolerance));
        t.done_on = Event::kDepthReached;
        t.behaviors.push_back({use(s, "depth"), 1.0, {{kDepth, t.depth_m}, {kTolerance, t.tolerance_m}}});
        break;
      case TaskKind::kSurface:
        t.done_on = Event::kDepthReached;
        t.behaviors.push_back({use(s, "surface"), 1.0, {}});
        break;
      case TaskKind::kCircumnavigate: {
        t.side = s.choice_or("side", "port", {"port", "starboard"}) == "port" ? -1.0 : 1.0;
        t.standoff_m = s.number_or(kStandoff, 4.0, range(kStandoff));
        t.depth_m = s.number(kDepth, range(kDepth));
        t.speed_mps = s.number_or(kSpeed, 0.8, range(kSpeed));
        t.behaviors.push_back({use(s, "wall"), 1.0, {{kSide, t.side}, {kStandoff, t.standoff_m}, {kSpeed, t.speed_mps}}});
        t.behaviors.push_back({use(s, "depth"), 1.0, {{kDepth, t.depth_m}}});
        if (s.has(kX) || s.has(kY)) {  // where to leave the wall: its go-to only says when
          t.x_m = s.number(kX, range(kX));
          t.y_m = s.number(kY, range(kY));
          t.tolerance_m = s.number_or(kTolerance, 1.5, range(kRadius));
          t.done_on = Event::kPositionReached;
          t.behaviors.push_back({use(s, "goto"), 0.2,
                                 {{kX, t.x_m}, {kY, t.y_m}, {kSpeed, t.speed_mps}, {kRadius, t.tolerance_m}}});
        } else {
          t.duration_s = s.number("duration_s", Range::positive());
        }
        break;
      }
      case TaskKind::kHold:
        t.depth_m = s.number(kDepth, range(kDepth));
        t.duration_s = s.number("duration_s", Range::positive());
        t.behaviors.push_back({use(s, "depth"), 1.0, {{kDepth, t.depth_m}}});
        break;
      case TaskKind::kTeleop:
        t.duration_s = s.number("duration_s", Range::positive());
        t.behaviors.push_back({use(s, "teleop"), 1.0, {}});
        if (s.has(kDepth)) {
          t.depth_m = s.number(kDepth, range(kDepth));
          t.behaviors.push_back({use(s, "depth"), 1.0, {{kDepth, t.depth_m}}});
        }
        break;
      case TaskKind::kBehaviors: {
        for (const auto& item : s.child("behaviors").items()) {
          item.allow_keys({"name", "priority", "parameters"});
          Activation a{item.string("name"), item.number_or("priority", 1.0, Range::positive()), {}};
          if (checks.known_behaviors && !checks.known_behaviors->count(a.name)) {
            item.fail("name", "no behaviour '" + a.name + "' in the reactive layer");
          }
          if (auto p = item.find("parameters")) {
            for (const auto& [key, value] : p->entries()) {
              const behaviors::ParamSpec* spec = behaviors::param(key);
              if (spec == nullptr) value.fail("", behaviors::check(key, 0.0));
              a.params[key] = value.as_number(spec->range);
            }
          }
          t.behaviors.push_back(std::move(a));
        }
        const std::string until = s.choice_or("until", "duration", {"position_reached", "depth_reached", "duration"});
        if (until == "duration") t.duration_s = s.number("duration_s", Range::positive());
        else t.done_on = events().at(until);
        break;
      }
      case TaskKind::kSend:
        t.peer = s.string("to");
        t.text = s.string("text");
        if (t.peer.empty()) s.fail("to", "must name a modem");
        if (t.text.empty() || t.text.size() > kMaxTextBytes) {
          s.fail("text", "must be 1-" + std::to_string(kMaxTextBytes) + " bytes (one acoustic packet)");
        }
        break;
      case TaskKind::kWaitMessage:
        t.peer = s.string("from");
        if (t.peer.empty()) s.fail("from", "must name a modem");
        t.text = s.string_or("text", "");
        if (s.has(kDepth)) {
          t.depth_m = s.number(kDepth, range(kDepth));
          t.behaviors.push_back({use(s, "depth"), 1.0, {{kDepth, t.depth_m}}});
        } else {
          t.behaviors.push_back({use(s, "surface"), 1.0, {}});
        }
        break;
    }
    if (const std::string why = too_deep(t, checks); !why.empty()) s.fail("depth_m", why);
    if (const std::string why = in_terrain(t, checks); !why.empty()) s.fail("x_m", why);
    t.on_done = i + 1 < entries.size() ? entries[i + 1].first : kEnd;
    if (t.free) t.on_failed = t.on_timeout = t.on_done;  // a free waypoint that fails is skipped
    m.tasks.push_back(std::move(t));
    nodes.push_back(s);
  }
  // Transitions, now that every id is known.
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    Task& t = m.tasks[i];
    const ConfigNode& s = nodes[i];
    const auto on = s.find("on");
    if (!on) continue;
    on->allow_keys({"done", "failed", "timeout"});
    if (t.free && on->has("done")) t.on_failed = t.on_timeout = on->string("done");
    for (const auto& [outcome, target] : on->entries()) {
      const std::string to = target.as_string();
      if (to != kEnd && to != kAbort && !m.find(to)) target.fail("", "no task '" + to + "' in the mission");
      (outcome == "done" ? t.on_done : outcome == "failed" ? t.on_failed : t.on_timeout) = to;
    }
  }
  m.start = root.string_or("start", m.tasks.front().id);
  if (!m.find(m.start)) root.fail("start", "no task '" + m.start + "' in the mission");
  // Every task must be reachable from the start.
  std::set<std::string> seen{m.start};
  std::deque<std::string> todo{m.start};
  while (!todo.empty()) {
    const Task* t = m.find(todo.front());
    todo.pop_front();
    for (const auto& to : {t->on_done, t->on_failed, t->on_timeout}) {
      if (m.find(to) && seen.insert(to).second) todo.push_back(to);
    }
  }
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    if (!seen.count(m.tasks[i].id)) nodes[i].fail("", "task '" + m.tasks[i].id + "' is unreachable from the start '" + m.start + "'");
  }
  return m;
}

Activation goto_activation(const std::string& behavior, const Task& t) {
  using namespace behaviors::key;
  return {behavior, 1.0, {{kX, t.x_m}, {kY, t.y_m}, {kDepth, t.depth_m}, {kSpeed, t.speed_mps}, {kRadius, t.tolerance_m}}};
}

std::string unreachable(const Task& t, const MissionChecks& checks) {
  const std::string deep = too_deep(t, checks);
  return deep.empty() ? in_terrain(t, checks) : deep;
}

}  // namespace devre::execution_core
