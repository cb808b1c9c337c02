#include "reactive/behaviors.h"

#include <cmath>
#include <stdexcept>

#include "devre/units.h"

namespace devre::reactive_core {
namespace {

// A parameter's range as the contract states it.
const Range& range_of(const std::string& param) { return behaviors::param(param)->range; }

}  // namespace

BehaviorConfig read_behavior(const std::string& name, const ConfigNode& s, const std::filesystem::path& rules_dir) {
  BehaviorConfig c;
  c.name = name;
  c.kind = s.has("kind") ? s.entry("kind", behavior_kinds(), "behaviour kind")->first : name;
  if (!behavior_kinds().count(c.kind)) {
    std::vector<std::string> kind_names;
    for (const auto& [k, spec] : behavior_kinds()) kind_names.push_back(k);
    s.fail_unknown("", "behaviour kind", c.kind, kind_names);
  }
  const KindSpec& spec = behavior_kinds().at(c.kind);
  std::vector<std::string> keys{"kind", "rules", "priority", "dominant", "enabled"};
  for (const auto& [p, def] : behaviors::common_params()) keys.push_back(p);
  for (const auto& [p, def] : spec.params) keys.push_back(p);
  s.allow_keys(keys);
  c.rules = rules_dir / s.string_or("rules", c.kind + ".fll");
  c.priority = s.number_or("priority", 1.0, Range::positive());
  c.dominant = s.boolean_or("dominant", false);
  c.enabled = s.boolean_or("enabled", true);
  for (const auto& [p, def] : behaviors::common_params()) c.params[p] = s.number_or(p, def, range_of(p));
  for (const auto& [p, def] : spec.params) {
    if (p == "side") {  // port | starboard in a file; -1 | 1 in a command
      c.params[p] = s.choice_or("side", "starboard", {"port", "starboard"}) == "port" ? -1.0 : 1.0;
      continue;
    }
    const Range& range = range_of(p);
    if (def && std::isnan(*def)) c.params[p] = s.has(p) ? s.number(p, range) : *def;  // optional, no default
    else if (def) c.params[p] = s.number_or(p, *def, range);
    else if (s.has(p)) c.params[p] = s.number(p, range);
    else s.fail(p, "missing: a " + c.kind + " behaviour needs it");
  }
  return c;
}

Behavior::Behavior(BehaviorConfig config)
    : config_(std::move(config)), rules_(RuleBase::load(config_.rules, reactive_vocabulary())) {
  const KindSpec& spec = behavior_kinds().at(config_.kind);
  for (const auto& in : rules_.inputs()) {
    if (in == "depth_m" || in == "speed_mps" || spec.feeds.count(in)) continue;
    std::vector<std::string> fed(spec.feeds.begin(), spec.feeds.end());
    fed.push_back("depth_m");
    fed.push_back("speed_mps");
    throw ConfigError(config_.rules.string(), 1, 1, "InputVariable",
                      "'" + in + "' is not fed to a " + config_.kind + " behaviour (it feeds: " + join(fed) + ")");
  }
  last_.behavior = config_.name;
  // A configuration built in code rather than read: the kind's defaults where a value is missing.
  config_.params.emplace("timeout_s", 0.0);
  for (const auto& [k, def] : spec.params) {
    if (config_.params.count(k)) continue;
    if (!def) throw std::invalid_argument(config_.name + ": parameter " + k + " missing");
    config_.params[k] = *def;
  }
  if (config_.kind == "follow_wall") wall_.reset(static_cast<int>(config_.params.at("side")), config_.params.at("window_s"));
}

std::string Behavior::check_update(const std::map<std::string, double>& params) const {
  const KindSpec& spec = behavior_kinds().at(config_.kind);
  for (const auto& [k, v] : params) {
    if (!spec.params.count(k) && k != "timeout_s") return "unknown parameter '" + k + "' for a " + config_.kind + " behaviour";
    if (const auto why = behaviors::check(k, v); !why.empty()) return why;
  }
  return "";
}

void Behavior::update(bool enabled, double priority, const std::map<std::string, double>& params) {
  config_.enabled = enabled;
  if (priority > 0) config_.priority = priority;
  for (const auto& [k, v] : params) config_.params[k] = v;
  reached_ = false;
  timed_out_ = false;
  since_s_.reset();
  if (config_.kind == "follow_wall") wall_.reset(static_cast<int>(config_.params.at("side")), config_.params.at("window_s"));
}

Proposal Behavior::propose(const Perception& in) {
  const NavSample& nav = in.nav;
  Proposal p;
  p.behavior = config_.name;
  p.priority = config_.priority;
  p.dominant = config_.dominant;
  const bool was_reached = reached_;
  just_reached_ = false;
  just_timed_out_ = false;
  starved_ = false;
  if (!config_.enabled) {
    last_ = p;
    return p;
  }
  // The deadline timer runs from the first cycle with this goal enabled.
  if (!since_s_) since_s_ = in.t_s;
  const double timeout_s = config_.params.at("timeout_s");
  std::map<std::string, double> rin{{"depth_m", nav.depth_m}, {"speed_mps", nav.speed_mps}};
  const auto& prm = config_.params;
  bool has_wall = false;
  if (behavior_kinds().at(config_.kind).needs_sonar) {
    const bool fresh = config_.kind == "follow_wall"
                           ? in.forward.fresh && (prm.at("side") > 0 ? in.starboard.fresh : in.port.fresh)
                           : in.forward.fresh && in.port.fresh && in.starboard.fresh;
    if (!fresh) {  // blind: no opinion rather than one from old readings
      starved_ = true;
      last_ = p;
      return p;
    }
  }
  if (config_.kind == "keep_heading") {
    rin["heading_error_deg"] = wrap_180_deg(prm.at("heading_deg") - nav.heading_deg);
  } else if (config_.kind == "keep_depth") {
    rin["depth_error_m"] = prm.at("depth_m") - nav.depth_m;
    if (std::abs(prm.at("depth_m") - nav.depth_m) <= prm.at("tolerance_m")) reached_ = true;
  } else if (config_.kind == "surface") {
    if (nav.depth_m <= prm.at("floating_depth_m") + prm.at("tolerance_m")) reached_ = true;
  } else if (config_.kind == "go_to_point") {
    const double dx = prm.at("x_m") - nav.x_m, dy = prm.at("y_m") - nav.y_m;
    const double distance = std::hypot(dx, dy);
    const bool with_depth = std::isfinite(prm.at("depth_m"));  // NaN: no goal depth
    const double dz = with_depth ? prm.at("depth_m") - nav.depth_m : 0.0;
    if (std::hypot(distance, dz) <= prm.at("radius_m")) reached_ = true;
    if (reached_) {  // there: no opinion on any axis any more, so the vehicle coasts to rest
      just_reached_ = !was_reached;
      p.activation = 1.0;
      p.outputs = {{"turn_deg", NAN}, {"surge_mps", NAN}};
      last_ = p;
      return p;
    }
    const double bearing = rad_to_deg(std::atan2(dy, dx));  // {E}: x north, y east
    rin["bearing_error_deg"] = wrap_180_deg(bearing - nav.heading_deg);
    rin["distance_m"] = distance;
    rin["speed_goal_mps"] = prm.at("speed_mps");
    rin["depth_error_m"] = dz;
  } else if (config_.kind == "avoid_obstacle") {
    const double d = prm.at("distance_m");
    rin["clearance_forward_m"] = in.forward.seen_m() - d;
    rin["clearance_port_m"] = in.port.seen_m() - d;
    rin["clearance_starboard_m"] = in.starboard.seen_m() - d;
    rin["side_balance_m"] = in.starboard.seen_m() - in.port.seen_m();
  } else if (config_.kind == "follow_wall") {
    const Echo& e = prm.at("side") > 0 ? in.starboard : in.port;
    // A wall further than acquire_m (default twice the standoff) is not the one to follow.
    const double acquire = std::isfinite(prm.at("acquire_m")) ? prm.at("acquire_m") : 2.0 * prm.at("standoff_m");
    if (e.fresh_reading) {
      if (e.status == Echo::kEcho && e.range_m <= acquire) {
        wall_.add_echo(e.t_s, hit_point(nav.x_m, nav.y_m, nav.heading_deg, e.mount_x_m, e.mount_y_m, e.axis_x, e.axis_y,
                                        e.range_m));
      } else {
        wall_.add_no_echo(e.t_s);
      }
    }
    const double standoff = prm.at("standoff_m");
    const auto w = wall_.wall(nav.x_m, nav.y_m, nav.heading_deg);
    has_wall = w.has_value();
    // No wall seen yet: the error the rules see is the range's (nothing there: the maximum).
    const double side_range = e.status == Echo::kEcho && e.range_m <= acquire ? e.range_m : e.max_range_m;
    rin["standoff_error_m"] = (w ? w->distance_m : side_range + std::abs(e.mount_y_m)) - standoff;
    rin["wall_angle_deg"] = w ? w->angle_deg : 0.0;
    rin["range_forward_m"] = in.forward.seen_m();
    rin["speed_goal_mps"] = prm.at("speed_mps");
  } else if (config_.kind == "teleop") {
    rin["deadman"] = in.joystick.held ? 1.0 : 0.0;
    rin["joy_surge"] = in.joystick.surge;
    rin["joy_yaw"] = in.joystick.yaw;
    rin["joy_heave"] = in.joystick.heave;
  }
  just_reached_ = reached_ && !was_reached;
  if (timeout_s > 0 && !reached_ && !timed_out_ && in.t_s - *since_s_ >= timeout_s) {
    timed_out_ = true;
    just_timed_out_ = true;
  }
  const auto r = rules_.evaluate(rin);
  p.activation = r.activation;
  p.outputs = r.outputs;
  if (config_.kind == "go_to_point" && !std::isfinite(prm.at("depth_m"))) {
    if (auto it = p.outputs.find("dive_m"); it != p.outputs.end()) it->second = NAN;  // depth left to others
  }
  if (config_.kind == "follow_wall") {
    if (auto it = p.outputs.find("turn_deg"); it != p.outputs.end()) {
      if (!has_wall) it->second = NAN;  // no wall seen yet: no opinion on where to turn
      else if (prm.at("side") < 0) it->second = -it->second;  // rules written for a starboard wall
    }
  }
  last_ = p;
  return p;
}

SetpointOut make_setpoint(const std::map<std::string, Decision>& decisions, const NavSample& nav) {
  SetpointOut s;
  if (auto it = decisions.find("turn_deg"); it != decisions.end()) s.heading_deg = wrap_360_deg(nav.heading_deg + it->second.value);
  if (auto it = decisions.find("dive_m"); it != decisions.end()) s.depth_m = std::max(0.0, nav.depth_m + it->second.value);
  if (auto it = decisions.find("surge_mps"); it != decisions.end()) s.surge_mps = it->second.value;
  return s;
}

}  // namespace devre::reactive_core
