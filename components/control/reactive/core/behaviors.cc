#include "reactive/behaviors.h"

#include <cmath>
#include <stdexcept>

namespace devre::reactive_core {
namespace {

double wrap180(double deg) { return std::remainder(deg, 360.0); }

// Parameters that must be > 0 (the others may be any finite number).
bool must_be_positive(const std::string& param) {
  return param == "radius_m" || param == "speed_mps" || param == "tolerance_m";
}
double wrap360(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0 ? w + 360.0 : w;
}

}  // namespace

const std::map<std::string, KindSpec>& behavior_kinds() {
  static const std::map<std::string, KindSpec> kinds{
      {"keep_heading", {{{"heading_deg", std::nullopt}}, {"heading_error_deg"}}},
      {"keep_depth", {{{"depth_m", std::nullopt}, {"tolerance_m", 0.3}}, {"depth_error_m"}}},
      {"surface", {{{"tolerance_m", 0.2}}, {}}},
      {"go_to_point",
       {{{"x_m", std::nullopt}, {"y_m", std::nullopt}, {"speed_mps", 1.0}, {"radius_m", 1.0}},
        {"bearing_error_deg", "distance_m", "speed_goal_mps"}}},
  };
  return kinds;
}

BehaviorConfig read_behavior(const std::string& name, const ConfigNode& s, const std::filesystem::path& rules_dir) {
  BehaviorConfig c;
  c.name = name;
  std::vector<std::string> kind_names;
  for (const auto& [k, spec] : behavior_kinds()) kind_names.push_back(k);
  c.kind = s.string_or("kind", name);
  if (!behavior_kinds().count(c.kind)) {
    s.fail(s.has("kind") ? "kind" : "", "unknown behaviour kind '" + c.kind + "' (allowed: " + join(kind_names) + ")");
  }
  const KindSpec& spec = behavior_kinds().at(c.kind);
  std::vector<std::string> keys{"kind", "rules", "priority", "dominant", "enabled"};
  for (const auto& [p, def] : spec.params) keys.push_back(p);
  s.allow_keys(keys);
  c.rules = rules_dir / s.string_or("rules", c.kind + ".fll");
  c.priority = s.number_or("priority", 1.0, Range::positive());
  c.dominant = s.boolean_or("dominant", false);
  c.enabled = s.boolean_or("enabled", true);
  for (const auto& [p, def] : spec.params) {
    const Range range = must_be_positive(p) ? Range::positive() : Range::between(-1e6, 1e6);
    if (def) c.params[p] = s.number_or(p, *def, range);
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
}

std::string Behavior::check_update(const std::map<std::string, double>& params) const {
  const KindSpec& spec = behavior_kinds().at(config_.kind);
  for (const auto& [k, v] : params) {
    if (!spec.params.count(k)) return "unknown parameter '" + k + "' for a " + config_.kind + " behaviour";
    if (!std::isfinite(v)) return "parameter '" + k + "' not finite";
    if (must_be_positive(k) && !(v > 0)) return "parameter '" + k + "' must be > 0";
  }
  return "";
}

void Behavior::update(bool enabled, double priority, const std::map<std::string, double>& params) {
  config_.enabled = enabled;
  if (priority > 0) config_.priority = priority;
  for (const auto& [k, v] : params) config_.params[k] = v;
  reached_ = false;
}

Proposal Behavior::propose(const NavSample& nav) {
  Proposal p;
  p.behavior = config_.name;
  p.priority = config_.priority;
  p.dominant = config_.dominant;
  const bool was_reached = reached_;
  just_reached_ = false;
  if (!config_.enabled) {
    last_ = p;
    return p;
  }
  std::map<std::string, double> in{{"depth_m", nav.depth_m}, {"speed_mps", nav.speed_mps}};
  const auto& prm = config_.params;
  if (config_.kind == "keep_heading") {
    in["heading_error_deg"] = wrap180(prm.at("heading_deg") - nav.heading_deg);
  } else if (config_.kind == "keep_depth") {
    in["depth_error_m"] = prm.at("depth_m") - nav.depth_m;
    if (std::abs(prm.at("depth_m") - nav.depth_m) <= prm.at("tolerance_m")) reached_ = true;
  } else if (config_.kind == "surface") {
    if (nav.depth_m <= prm.at("tolerance_m")) reached_ = true;
  } else if (config_.kind == "go_to_point") {
    const double dx = prm.at("x_m") - nav.x_m, dy = prm.at("y_m") - nav.y_m;
    const double distance = std::hypot(dx, dy);
    if (distance <= prm.at("radius_m")) reached_ = true;
    just_reached_ = reached_ && !was_reached;
    if (reached_) {  // there: no opinion on any axis any more, so the vehicle coasts to rest
      p.activation = 1.0;
      p.outputs = {{"turn_deg", NAN}, {"surge_mps", NAN}};
      last_ = p;
      return p;
    }
    const double bearing = std::atan2(dy, dx) * 180.0 / M_PI;  // {E}: x north, y east
    in["bearing_error_deg"] = wrap180(bearing - nav.heading_deg);
    in["distance_m"] = distance;
    in["speed_goal_mps"] = prm.at("speed_mps");
  }
  just_reached_ = reached_ && !was_reached;
  const auto r = rules_.evaluate(in);
  p.activation = r.activation;
  p.outputs = r.outputs;
  last_ = p;
  return p;
}

SetpointOut make_setpoint(const std::map<std::string, Decision>& decisions, const NavSample& nav) {
  SetpointOut s;
  if (auto it = decisions.find("turn_deg"); it != decisions.end()) s.heading_deg = wrap360(nav.heading_deg + it->second.value);
  if (auto it = decisions.find("dive_m"); it != decisions.end()) s.depth_m = std::max(0.0, nav.depth_m + it->second.value);
  if (auto it = decisions.find("surge_mps"); it != decisions.end()) s.surge_mps = it->second.value;
  return s;
}

}  // namespace devre::reactive_core
