#include "safety/supervisor.h"

#include <algorithm>
#include <cmath>

#include "devre/names.h"
#include "devre/text.h"
#include "devre/units.h"
#include "navigation/navigator.h"

namespace devre::safety_core {
namespace {

struct RuleSpec {
  const char* name;
  Level level;                        // default response
  std::vector<std::string> keys;      // besides level and for_s
};

const std::vector<RuleSpec>& specs() {
  static const std::vector<RuleSpec> kSpecs{
      {"max_depth", Level::kAbort, {"depth_m"}},
      {"min_altitude", Level::kAbort, {"altitude_m"}},
      {"cage", Level::kAbort, {"polygon_m"}},
      {"nav_stale", Level::kAbort, {"after_s", "max_depth_sigma_m", "max_position_sigma_m", "startup_s"}},
      {"sensor_faulted", Level::kWarn, {"sensors"}},
      {"bottle_low", Level::kAbort, {"min_bar"}},
      {"leak", Level::kAbort, {}},
      {"component_missing", Level::kEmergency, {"components", "after_s", "startup_s"}},
      {"link_lost", Level::kAbort, {"component", "after_s", "startup_s"}},
  };
  return kSpecs;
}


}  // namespace

const char* to_string(Level level) {
  static constexpr EnumName<Level> kNames[] = {
      {Level::kOk, "OK"}, {Level::kWarn, "WARN"}, {Level::kAbort, "ABORT"}, {Level::kEmergency, "EMERGENCY"}};
  return name_of(kNames, level);
}

bool inside(const std::vector<Point>& polygon, Point p) {
  bool in = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point a = polygon[i], b = polygon[j];
    // On the edge a-b: inside.
    const double cross = (b.x_m - a.x_m) * (p.y_m - a.y_m) - (b.y_m - a.y_m) * (p.x_m - a.x_m);
    if (std::abs(cross) < 1e-12 && p.x_m >= std::min(a.x_m, b.x_m) && p.x_m <= std::max(a.x_m, b.x_m) &&
        p.y_m >= std::min(a.y_m, b.y_m) && p.y_m <= std::max(a.y_m, b.y_m)) {
      return true;
    }
    if ((a.y_m > p.y_m) != (b.y_m > p.y_m) && p.x_m < (b.x_m - a.x_m) * (p.y_m - a.y_m) / (b.y_m - a.y_m) + a.x_m) in = !in;
  }
  return in;
}

std::vector<Rule> rules_from_config(const ConfigNode& rules, const std::set<std::string>& components,
                                    std::optional<double> vehicle_max_depth_m, bool can_abort) {
  std::vector<Rule> out;
  auto known = [&](const ConfigNode& at, const std::string& key, const std::string& name) {
    if (components.count(name) == 0) {
      std::vector<std::string> all(components.begin(), components.end());
      at.fail(key, "no component '" + name + "' in the scenario (it has: " + join(all) + ")");
    }
  };
  if (rules.defined()) {
    if (!rules.is_map()) rules.fail("", "a map of rules: {max_depth: {depth_m: 10, level: abort}, ...}");
    for (const auto& entry : rules.entries()) {
      const std::string& name = entry.first;  // named, not bound: lambdas capture it
      const ConfigNode& node = entry.second;
      const auto spec = std::find_if(specs().begin(), specs().end(), [&](const RuleSpec& s) { return name == s.name; });
      if (spec == specs().end()) {
        std::vector<std::string> names;
        for (const auto& s : specs()) names.emplace_back(s.name);
        rules.fail(name, "unknown rule '" + name + "' (allowed: " + join(names) + ")");
      }
      Rule r;
      r.name = name;
      if (node.defined() && !node.is_map()) node.fail("", "a rule is a map: {level: warn | abort | emergency, ...}");
      std::vector<std::string> keys = spec->keys;
      keys.insert(keys.end(), {"level", "for_s"});
      node.allow_keys(keys);
      // A rule's default abort becomes an emergency where there is no mission layer to abort to.
      const Level by_default = spec->level == Level::kAbort && !can_abort ? Level::kEmergency : spec->level;
      const char* fallback = by_default == Level::kWarn ? "warn" : by_default == Level::kAbort ? "abort" : "emergency";
      const std::string level = node.choice_or("level", fallback, {"warn", "abort", "emergency"});
      r.level = level == "warn" ? Level::kWarn : level == "abort" ? Level::kAbort : Level::kEmergency;
      if (r.level == Level::kAbort && !can_abort) {
        node.fail("level", "abort hands the vehicle to the mission's surface behaviour, and the scenario has no "
                           "mission layer (execution): use emergency (thrusters to zero) or warn");
      }
      r.for_ns = s_to_ns(node.number_or("for_s", 0.0, Range::at_least(0.0)));
      if (name == "max_depth") {
        if (!node.has("depth_m") && !vehicle_max_depth_m) node.fail("depth_m", "missing (the vehicle file gives no max_depth_m)");
        r.limit = node.number_or("depth_m", vehicle_max_depth_m.value_or(0.0), Range::positive());
      } else if (name == "min_altitude") {
        r.limit = node.number("altitude_m", Range::positive());
      } else if (name == "cage") {
        const ConfigNode poly = node.child("polygon_m");
        if (!poly.is_sequence()) poly.fail("", "a list of corners [[x, y], ...] in {E} [m]");
        for (const auto& corner : poly.items()) {
          if (!corner.is_sequence() || corner.items().size() != 2) corner.fail("", "a corner is [x, y] [m]");
          const auto xy = corner.items();
          r.polygon.push_back({xy[0].as_number(Range::between(-1e7, 1e7)), xy[1].as_number(Range::between(-1e7, 1e7))});
        }
        if (r.polygon.size() < 3) poly.fail("", "a cage needs at least three corners (has " + std::to_string(r.polygon.size()) + ")");
      } else if (name == "nav_stale") {
        r.after_ns = s_to_ns(node.number_or("after_s", 1.0, Range::positive()));
        r.startup_ns = s_to_ns(node.number_or("startup_s", 30.0, Range::positive()));
        r.max_depth_sigma_m = node.number_or("max_depth_sigma_m", 0.0, Range::at_least(0.0));
        r.max_position_sigma_m = node.number_or("max_position_sigma_m", 0.0, Range::at_least(0.0));
      } else if (name == "sensor_faulted") {
        if (node.has("sensors")) {
          r.names = node.strings("sensors");
          for (const auto& s : r.names) known(node, "sensors", s);
        }
      } else if (name == "bottle_low") {
        r.limit = node.number("min_bar", Range::positive());
      } else if (name == "component_missing") {
        r.names = node.strings("components");
        if (r.names.empty()) node.fail("components", "name at least one component");
        for (const auto& c : r.names) known(node, "components", c);
        r.after_ns = s_to_ns(node.number_or("after_s", 3.0, Range::positive()));
        r.startup_ns = s_to_ns(node.number_or("startup_s", 30.0, Range::positive()));
      } else if (name == "link_lost") {
        r.names = {node.string_or("component", "console")};
        known(node, "component", r.names.front());
        r.after_ns = s_to_ns(node.number_or("after_s", 10.0, Range::positive()));
        r.startup_ns = s_to_ns(node.number_or("startup_s", 30.0, Range::positive()));
      }
      out.push_back(std::move(r));
    }
  }
  // The vehicle's own limit is always watched.
  const bool has_depth = std::any_of(out.begin(), out.end(), [](const Rule& r) { return r.name == "max_depth"; });
  if (!has_depth && vehicle_max_depth_m) {
    Rule r;
    r.name = "max_depth";
    r.level = can_abort ? Level::kAbort : Level::kEmergency;
    r.limit = *vehicle_max_depth_m;
    out.push_back(std::move(r));
  }
  return out;
}

Supervisor::Supervisor(std::vector<Rule> rules, std::int64_t started_ns, std::int64_t started_wall_ns)
    : rules_(std::move(rules)),
      started_ns_(started_ns),
      started_wall_ns_(started_wall_ns),
      since_(rules_.size()),
      tripped_(rules_.size(), false),
      holding_(rules_.size(), false) {}

std::string Supervisor::holds(const Rule& r, const Inputs& in) const {
  const auto& nav = in.nav;
  if (r.name == "max_depth") {
    if (nav && nav->depth_m > r.limit) return line_format("depth %.2f m below the limit %.2f m", nav->depth_m, r.limit);
  } else if (r.name == "min_altitude") {
    if (in.altitude_m && *in.altitude_m < r.limit) return line_format("altitude %.2f m above the bottom, under %.2f m", *in.altitude_m, r.limit);
  } else if (r.name == "cage") {
    if (nav && !inside(r.polygon, {nav->x_m, nav->y_m})) return line_format("position (%.1f, %.1f) m outside the cage", nav->x_m, nav->y_m);
  } else if (r.name == "nav_stale") {
    if (!nav) {  // none yet: the grace of the start-up
      if (in.now_ns - started_ns_ > r.startup_ns) return line_format("no nav/state in the %.1f s since the start", ns_to_s(in.now_ns - started_ns_));
    } else if (in.now_ns - nav->seen_ns > r.after_ns) {
      return line_format("no nav/state for %.1f s", ns_to_s(in.now_ns - nav->seen_ns));
    }
    const bool depth_known = nav && nav->depth_var_m2 < nav_core::kUnknownVariance;
    if (nav && !depth_known && in.now_ns - started_ns_ > r.startup_ns) {
      return line_format("no depth in the %.1f s since the start", ns_to_s(in.now_ns - started_ns_));
    }
    if (depth_known && r.max_depth_sigma_m > 0 && nav->depth_var_m2 > r.max_depth_sigma_m * r.max_depth_sigma_m) {
      return line_format("depth uncertainty %.2f m above %.2f m", std::sqrt(nav->depth_var_m2), r.max_depth_sigma_m);
    }
    if (nav && r.max_position_sigma_m > 0 && nav->position_var_m2 > r.max_position_sigma_m * r.max_position_sigma_m) {
      return line_format("position uncertainty %.1f m above %.1f m", std::sqrt(nav->position_var_m2), r.max_position_sigma_m);
    }
  } else if (r.name == "sensor_faulted") {
    if (!nav) return "";
    std::vector<std::string> hit;
    for (const auto& f : nav->sensors_faulted) {
      const std::string id = f.substr(0, f.find(':'));
      if (r.names.empty() || std::find(r.names.begin(), r.names.end(), id) != r.names.end()) hit.push_back(f);
    }
    if (!hit.empty()) return "navigation left out " + join(hit, "; ");
  } else if (r.name == "bottle_low") {
    if (in.bottle_bar && *in.bottle_bar < r.limit) return line_format("bottle %.1f bar under %.1f bar", *in.bottle_bar, r.limit);
  } else if (r.name == "leak") {
    if (in.leak && *in.leak) return "water in the hull";
  } else if (r.name == "component_missing" || r.name == "link_lost") {
    if (in.lockstep) return "";
    std::vector<std::string> gone;
    for (const auto& c : r.names) {
      const auto it = in.heartbeat_wall_ns.find(c);
      if (it == in.heartbeat_wall_ns.end()) {  // never heard: its grace runs from the supervisor's start
        if (in.wall_ns - started_wall_ns_ > r.startup_ns) gone.push_back(c + line_format(" (never heard in %.1f s)", ns_to_s(in.wall_ns - started_wall_ns_)));
      } else if (in.wall_ns - it->second > r.after_ns) {
        gone.push_back(c + line_format(" (silent %.1f s)", ns_to_s(in.wall_ns - it->second)));
      }
    }
    if (!gone.empty()) return (r.name == "link_lost" ? "surface link lost: " : "missing: ") + join(gone);
  }
  return "";
}

std::vector<Trip> Supervisor::step(const Inputs& in) {
  std::vector<Trip> fresh;
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    const Rule& r = rules_[i];
    const std::string why = holds(r, in);
    holding_[i] = !why.empty();
    if (why.empty()) {
      since_[i].reset();
      tripped_[i] = false;  // cleared: the next time it holds is a new trip (the level stays)
      continue;
    }
    if (!since_[i]) since_[i] = in.now_ns;
    if (tripped_[i] || in.now_ns - *since_[i] < r.for_ns) continue;
    tripped_[i] = true;
    Trip t{r.name, r.level, in.now_ns, why};
    trips_.push_back(t);
    fresh.push_back(t);
    level_ = std::max(level_, r.level);
  }
  return fresh;
}

std::vector<std::string> Supervisor::active() const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    if (holding_[i]) names.push_back(rules_[i].name);
  }
  return names;
}

bool Supervisor::reset(std::string& why) {
  const auto holding = active();
  if (!holding.empty()) {
    why = "refused: " + join(holding) + " still hold" + (holding.size() == 1 ? "s" : "");
    return false;
  }
  level_ = Level::kOk;
  trips_.clear();
  std::fill(tripped_.begin(), tripped_.end(), false);
  ++resets_;
  why.clear();
  return true;
}

}  // namespace devre::safety_core
