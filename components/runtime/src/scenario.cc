#include "devre/runtime/scenario.h"

#include <cstdlib>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "devre/runtime/scenario_faults.h"

namespace devre {
namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 63) return false;
  for (char c : s) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
          c == '_' || c == '-')) {
      return false;
    }
  }
  return true;
}

std::string strip_digits(const std::string& s) {
  std::size_t end = s.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(s[end - 1]))) --end;
  return s.substr(0, end);
}

SourceMode parse_source(const std::string& s) { return value_named(kSourceModeNames, s).value_or(SourceMode::kOff); }

// splitmix64: a good 64-bit mixer for deriving independent seeds.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

namespace {

// A section's `step:` key.
StepPolicy parse_step(const ConfigNode& step) {
  StepPolicy p;
  std::string on;
  if (step.is_map()) {
    step.allow_keys({"on", "watchdog_s"});
    on = step.choice("on", {"period", "data"});
    p.watchdog_s = step.number_or("watchdog_s", 0.0, Range::positive());
    if (on == "period" && step.has("watchdog_s")) step.fail("watchdog_s", "only for step on data (a periodic step needs no watchdog)");
  } else if (step.is_scalar()) {
    on = step.as_string();
    if (on != "period" && on != "data") step.fail("", "unknown value '" + on + "' (allowed: period, data)");
  } else {
    step.fail("", "expected period, data or {on: data, watchdog_s: S}");
  }
  p.on = on == "data" ? StepPolicy::On::kData : StepPolicy::On::kPeriod;
  return p;
}

}  // namespace

std::shared_ptr<Scenario> Scenario::load(const std::filesystem::path& file, const ComponentKinds& kinds,
                                         const Overrides& overrides) {
  auto s = std::make_shared<Scenario>();
  s->file_ = file;
  s->root_ = ConfigNode::load_file(file);
  const ConfigNode& root = s->root_;
  if (!root.is_map()) root.fail("", "a scenario must be a map of keys");
  overrides.apply(root);
  root.allow_keys({"name", "description", "domain_id", "network", "seed", "clock", "duration_s", "mode",
                   "world", "vehicle", "mission", "sensors", "actuators", "components", "deploy", "faults",
                   "security", "vehicles"});

  s->name_ = root.string("name");
  if (!valid_name(s->name_)) {
    root.fail("name", "'" + s->name_ + "' is not a valid name (allowed: 1-63 of a-z 0-9 _ -)");
  }
  s->description_ = root.string_or("description", "");
  s->domain_id_ = static_cast<int>(root.integer_or("domain_id", 0, Range::between(0, 232)));
  s->network_ = parse_network(root.choice_or("network", "local", {"local", "lab"}));
  s->seed_ = static_cast<std::uint64_t>(root.integer_or("seed", 1, Range::between(0, 9.0e15)));
  s->duration_s_ = root.number_or("duration_s", 0.0, Range::at_least(0.0));
  s->mode_ = root.choice_or("mode", "", {"real", "virtual", "hybrid"});
  if (auto clock = root.find("clock")) {
    clock->allow_keys({"mode", "speed", "timeout_s"});
    s->clock_mode_ = clock->choice_or("mode", "realtime", {"realtime", "lockstep"});
    if (clock->has("speed")) {
      const std::string speed = clock->string_or("speed", "");
      if (speed == "max") {
        s->clock_speed_ = 0.0;
      } else {
        char* end = nullptr;
        const double v = std::strtod(speed.c_str(), &end);
        if (speed.empty() || *end != '\0' || !(v > 0.0 && v <= 1e6)) {
          clock->fail("speed", "'" + speed + "' is not allowed (allowed: max, or times real time in (0, 1e6])");
        }
        s->clock_speed_ = v;
      }
    }
    s->clock_timeout_s_ = clock->number_or("timeout_s", 10.0, {0.0, 3600.0, true});
  }
  if (auto security = root.find("security")) {
    security->allow_keys({"keystore"});
    s->keystore_ = security->file_path("keystore");
  }
  if (root.has("world")) s->world_ = root.include("world");
  if (root.has("vehicle")) s->vehicle_ = root.include("vehicle");
  if (root.has("mission")) s->mission_ = root.include("mission");

  if (auto c = root.find("components")) s->load_instances(*c, Role::kControl, kinds);
  if (auto c = root.find("sensors")) s->load_instances(*c, Role::kSensor, kinds);
  if (auto c = root.find("actuators")) s->load_instances(*c, Role::kActuator, kinds);
  if (auto v = root.find("vehicles")) s->load_vehicles(*v, kinds);
  if (s->instances_.empty()) root.fail("components", "a scenario must run at least one component");
  // A scenario with sensors or actuators gets the keeper of the source selection unless it
  // names one itself.
  const bool has_devices = std::any_of(s->instances_.begin(), s->instances_.end(), [](const ComponentConfig& c) {
    return c.role == Role::kSensor || c.role == Role::kActuator;
  });
  if (has_devices && kinds.find_kind(kSourcesKind) != nullptr &&
      std::none_of(s->instances_.begin(), s->instances_.end(),
                   [](const ComponentConfig& c) { return c.kind == kSourcesKind; })) {
    ComponentConfig keeper;
    keeper.name = kSourcesKind;
    keeper.kind = kSourcesKind;
    keeper.role = kinds.find_kind(kSourcesKind)->role;
    keeper.section = ConfigNode();
    s->instances_.push_back(std::move(keeper));
    s->implicit_.push_back(kSourcesKind);
  }
  if (auto d = root.find("deploy")) {
    s->load_deploy(*d);
  } else {
    for (const auto& v : s->vehicles_) {  // a vehicle's site names one of deploy.sites
      if (!v.site.empty()) v.node.fail("site", "the scenario has no deploy.sites to put '" + v.site + "' in");
    }
  }
  for (auto& inst : s->instances_) inst.scenario = s.get();
  // The faults, checked whole now (each device reads its own when it configures).
  if (auto f = root.find("faults")) faults::read_faults(*f, faults::scenario_devices(*s));
  return s;
}

void Scenario::load_vehicles(const ConfigNode& section, const ComponentKinds& kinds) {
  if (!section.is_map() || section.entries().empty()) section.fail("", "expected a map of vehicles by name");
  for (auto& [name, node] : section.entries()) {
    if (!valid_name(name)) section.fail(name, "'" + name + "' is not a valid vehicle name (allowed: 1-63 of a-z 0-9 _ -)");
    if (!node.is_map()) node.fail("", "expected the vehicle's keys (vehicle, mission, start, site, sensors, actuators, components)");
    node.allow_keys({"vehicle", "mission", "start", "site", "sensors", "actuators", "components"});
    VehicleSpec v;
    v.name = name;
    v.node = node;
    v.vehicle = node.has("vehicle") ? std::optional<ConfigNode>(node.include("vehicle")) : vehicle_;
    v.mission = node.has("mission") ? std::optional<ConfigNode>(node.include("mission")) : mission_;
    if (auto start = node.find("start")) {
      start->allow_keys({"position_m", "heading_deg"});
      if (start->has("position_m")) {
        const auto p = start->numbers("position_m", 3, Range::between(-1e7, 1e7));
        v.start_position_m = std::array<double, 3>{p[0], p[1], p[2]};
      }
      if (start->has("heading_deg")) v.start_heading_deg = start->number("heading_deg", Range::between(-180, 360));
    }
    v.site = node.string_or("site", "");
    vehicles_.push_back(std::move(v));
    if (auto c = node.find("components")) load_instances(*c, Role::kControl, kinds, name);
    if (auto c = node.find("sensors")) load_instances(*c, Role::kSensor, kinds, name);
    if (auto c = node.find("actuators")) load_instances(*c, Role::kActuator, kinds, name);
  }
}

void Scenario::load_instances(const ConfigNode& section, Role section_role,
                              const ComponentKinds& kinds, const std::string& vehicle) {
  const bool sourced = section_role == Role::kSensor || section_role == Role::kActuator;
  for (auto& [local_name, node] : section.entries()) {
    if (!valid_name(local_name)) {
      section.fail(local_name, "'" + local_name + "' is not a valid instance name (allowed: 1-63 of a-z 0-9 _ -)");
    }
    const std::string name = vehicle.empty() ? local_name : vehicle + "/" + local_name;
    for (const auto& other : instances_) {
      if (other.name == name) section.fail(local_name, "duplicate component name (also at " + other.section.path() + ")");
    }
    if (node.defined() && !node.is_map()) node.fail("", "expected a map of parameters");
    ComponentConfig cfg;
    cfg.name = name;
    cfg.vehicle = vehicle;
    cfg.kind = node.string_or("kind", "");
    if (cfg.kind.empty()) cfg.kind = kinds.find_kind(local_name) ? local_name : strip_digits(local_name);
    const KindInfo* entry = kinds.find_kind(cfg.kind);
    std::vector<std::string> allowed = kinds.kinds(section_role);
    if (section_role == Role::kControl) {
      for (const auto& k : kinds.kinds(Role::kModel)) allowed.push_back(k);
    }
    const bool role_ok = entry != nullptr && (entry->role == section_role ||
                                              (section_role == Role::kControl && entry->role == Role::kModel));
    if (entry != nullptr && !role_ok) {
      const char* where = entry->role == Role::kSensor ? "sensors" : entry->role == Role::kActuator ? "actuators" : "components";
      node.fail(node.has("kind") ? "kind" : "", "'" + cfg.kind + "' is a " + to_string(entry->role) +
                                                     " kind: declare it under " + where + ":");
    }
    if (!role_ok) {
      node.fail(node.has("kind") ? "kind" : "", "unknown " + std::string(to_string(section_role)) +
                                                     " kind '" + cfg.kind + "' (allowed: " + join(allowed) + ")");
    }
    cfg.role = entry->role;
    std::vector<std::string> reserved{"kind", "step"};
    if (const auto step = node.find("step")) cfg.step = parse_step(*step);
    if (sourced) {
      reserved.push_back("source");
      std::string source = node.choice_or("source", "", {"real", "virtual", "off", "replay"});
      if (source.empty()) {
        if (mode_ == "virtual") source = "virtual";
        else if (mode_ == "real") source = "real";
        else if (mode_ == "hybrid" && section_role == Role::kActuator) source = "real";
        else if (mode_ == "hybrid") {
          node.fail("source", "hybrid mode needs an explicit source for each sensor (allowed: real, virtual, off)");
        } else {
          node.fail("source", "no source given and the scenario has no mode (allowed: real, virtual, off)");
        }
      }
      cfg.source = parse_source(source);
    }
    cfg.section = node.reserve(reserved);
    instances_.push_back(std::move(cfg));
  }
}

void Scenario::load_deploy(const ConfigNode& deploy) {
  deploy.allow_keys({"sites"});
  std::map<std::string, std::string> placed;  // component -> site
  for (auto& [site_name, node] : deploy.child("sites").entries()) {
    node.allow_keys({"host", "components", "security"});
    Site site;
    site.name = site_name;
    if (const ComponentConfig* same = instance(site_name);
        same != nullptr && (same->role == Role::kSensor || same->role == Role::kActuator)) {
      deploy.child("sites").fail(site_name, "site '" + site_name + "' has the name of a device: a fault on '" + site_name +
                                                "' would mean either (rename the site)");
    }
    site.host = node.string("host");
    if (auto security = node.find("security")) {
      security->allow_keys({"keystore"});
      site.keystore = security->file_path("keystore");
    }
    if (site.host.empty()) node.fail("host", "must not be empty");
    const ConfigNode list = node.child("components");
    for (const auto& item : list.items()) {
      const std::string c = item.as_string();
      if (instance(c) == nullptr) {
        std::vector<std::string> names;
        for (const auto& i : instances_) names.push_back(i.name);
        item.fail("", "unknown component '" + c + "' (allowed: " + join(names) + ")");
      }
      auto [it, fresh] = placed.emplace(c, site_name);
      if (!fresh) item.fail("", "component '" + c + "' is already deployed on site '" + it->second + "'");
      site.components.push_back(c);
    }
    sites_.push_back(std::move(site));
  }
  // A vehicle's `site:` takes its components that no site lists.
  for (const auto& v : vehicles_) {
    if (v.site.empty()) continue;
    auto it = std::find_if(sites_.begin(), sites_.end(), [&](const Site& s) { return s.name == v.site; });
    if (it == sites_.end()) {
      std::vector<std::string> names;
      for (const auto& s : sites_) names.push_back(s.name);
      v.node.fail("site", "unknown site '" + v.site + "' (allowed: " + join(names) + ")");
    }
    for (const auto& i : instances_) {
      if (i.vehicle == v.name && placed.emplace(i.name, v.site).second) it->components.push_back(i.name);
    }
  }
  for (const auto& i : instances_) {
    if (placed.count(i.name) != 0) continue;
    const bool implicit = std::find(implicit_.begin(), implicit_.end(), i.name) != implicit_.end();
    if (!implicit || sites_.empty()) deploy.fail("sites", "component '" + i.name + "' is not deployed on any site");
    sites_.front().components.push_back(i.name);  // implicit services go with the first site
  }
}

const ComponentConfig* Scenario::instance(const std::string& name) const {
  for (const auto& i : instances_) {
    if (i.name == name) return &i;
  }
  return nullptr;
}

const Site* Scenario::site(const std::string& name) const {
  for (const auto& s : sites_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> Scenario::vehicle_names() const {
  std::vector<std::string> out;
  for (const auto& v : vehicles_) out.push_back(v.name);
  return out;
}

const VehicleSpec* Scenario::vehicle_spec(const std::string& name) const {
  for (const auto& v : vehicles_) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

const std::optional<ConfigNode>& Scenario::vehicle_of(const ComponentConfig& c) const {
  const VehicleSpec* v = vehicle_spec(c.vehicle);
  return v != nullptr ? v->vehicle : vehicle_;
}

const std::optional<ConfigNode>& Scenario::mission_of(const ComponentConfig& c) const {
  const VehicleSpec* v = vehicle_spec(c.vehicle);
  return v != nullptr ? v->mission : mission_;
}

const ConfigNode& Scenario::require_vehicle(const ComponentConfig& c) const {
  const VehicleSpec* v = vehicle_spec(c.vehicle);
  if (v == nullptr) return require_vehicle(c.name);
  if (!v->vehicle) v->node.fail("vehicle", "component '" + c.name + "' needs a vehicle file (here or the scenario's vehicle:)");
  return *v->vehicle;
}

const ConfigNode& Scenario::require_mission(const ComponentConfig& c) const {
  const VehicleSpec* v = vehicle_spec(c.vehicle);
  if (v == nullptr) return require_mission(c.name);
  if (!v->mission) v->node.fail("mission", "component '" + c.name + "' needs a mission file (here or the scenario's mission:)");
  return *v->mission;
}

const ConfigNode& Scenario::require_vehicle(const std::string& who) const {
  if (!vehicle_) root_.fail("vehicle", "component '" + who + "' needs a vehicle file");
  return *vehicle_;
}
const ConfigNode& Scenario::require_world(const std::string& who) const {
  if (!world_) root_.fail("world", "component '" + who + "' needs a world file");
  return *world_;
}
const ConfigNode& Scenario::require_mission(const std::string& who) const {
  if (!mission_) root_.fail("mission", "component '" + who + "' needs a mission file");
  return *mission_;
}

std::string output_dir_of(const ComponentConfig& c, const std::string& fallback) {
  if (c.scenario == nullptr) return "out/" + fallback;
  return "out/" + c.scenario->name() + (c.vehicle.empty() ? "" : "/" + c.vehicle);
}

std::uint64_t Scenario::seed_for(const std::string& id) const {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the id
  for (unsigned char c : id) h = (h ^ c) * 1099511628211ULL;
  return mix64(mix64(seed_) ^ h);
}

}  // namespace devre
