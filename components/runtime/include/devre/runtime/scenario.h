#pragma once
// A scenario: one experiment, as a YAML file (scenarios/*.yaml). The loader knows only the
// scenario's own keys; each component validates its own section when it is configured.
//
//   name: virtual_depth                 # required, [a-z0-9_-]
//   description: ...
//   domain_id: 0                        # DDS domain [0, 232]
//   network: local | lab                # participant profile (idl/qos/profiles.xml)
//   seed: 42                            # random seed; each component derives its own stream
//   clock: {mode: realtime}             # or {mode: lockstep, speed: max | X, timeout_s: 10}
//   duration_s: 60                      # default run length for `devre run` (0 = until Ctrl-C)
//   mode: virtual | real | hybrid       # default source of sensors and actuators
//   world: ../worlds/dock.yaml          # files resolve relative to this file
//   vehicle: vehicles/garbi.yaml
//   mission: missions/depth.yaml
//   sensors:   {compass1: {source: virtual, ...}, ...}
//   actuators: {thrusters: {source: virtual, ...}}
//   components: {dynamics: {...}, navigation: {...}, ...}
//   deploy: {sites: {onboard: {host: garbi.local, components: [navigation, lowlevel]}, ...}}
//   vehicles:                           # a fleet (docs/ARCHITECTURE.md, "A fleet")
//     alpha:
//       vehicle: vehicles/garbi.yaml    # default: the scenario's vehicle file
//       mission: missions/alpha.yaml    # default: the scenario's mission file
//       start: {position_m: [0, 0, 0], heading_deg: 0}   # the dynamics' and navigation's start
//       site: onboard_alpha             # where its components run unless a site lists them
//       sensors: {...}, actuators: {...}, components: {...}   # its own, named alpha/<name>
//
// An instance's kind is its `kind` key, else its name, else its name without trailing digits
// (compass1 -> compass).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/component_config.h"
#include "devre/runtime/config.h"
#include "devre/runtime/overrides.h"

namespace devre {

struct Site {
  std::string name;
  std::string host;
  std::vector<std::string> components;
  std::filesystem::path keystore;  // its `security: {keystore: DIR}`; empty: the scenario's
};

// A vehicle of a fleet: the scenario's `vehicles:` section. Its instances are named
// "<vehicle>/<name>" and their topics are the vehicle's own (topics::of_vehicle).
struct VehicleSpec {
  std::string name;
  std::optional<ConfigNode> vehicle, mission;  // its vehicle and mission files, parsed
  std::optional<std::array<double, 3>> start_position_m;  // {E} [m]
  std::optional<double> start_heading_deg;
  std::string site;  // "" when deploy.sites places its components
  ConfigNode node;   // its section, for errors
};

// The kind of the source-selection keeper, added to every scenario that has sensors or
// actuators (on the first deploy site unless a site names it).
inline constexpr const char* kSourcesKind = "sources";

class Scenario {
 public:
  // Loads and validates the scenario's own keys and the structure of its sections, with
  // `overrides` (a campaign's run) applied first. Throws ConfigError.
  static std::shared_ptr<Scenario> load(const std::filesystem::path& file, const ComponentKinds& kinds,
                                        const Overrides& overrides = {});

  const std::filesystem::path& file() const { return file_; }
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  int domain_id() const { return domain_id_; }
  void set_domain_id(int domain_id) { domain_id_ = domain_id; }
  Network network() const { return network_; }
  std::uint64_t seed() const { return seed_; }
  double duration_s() const { return duration_s_; }
  const std::string& mode() const { return mode_; }
  const std::string& clock_mode() const { return clock_mode_; }
  // Lockstep pace in times real time; 0 = as fast as possible (`speed: max`, the default).
  double clock_speed() const { return clock_speed_; }
  // Lockstep: a site silent this long (wall seconds) is a fault.
  double clock_timeout_s() const { return clock_timeout_s_; }

  // Included files, parsed; nullopt if the scenario names none.
  const std::optional<ConfigNode>& world() const { return world_; }
  const std::optional<ConfigNode>& vehicle() const { return vehicle_; }
  const std::optional<ConfigNode>& mission() const { return mission_; }
  // Fails at the scenario's top level if the file is absent (for components that need it).
  const ConfigNode& require_vehicle(const std::string& who) const;
  const ConfigNode& require_world(const std::string& who) const;
  const ConfigNode& require_mission(const std::string& who) const;

  // A fleet's vehicles, in the file's order; empty for a one-vehicle scenario.
  const std::vector<VehicleSpec>& vehicles() const { return vehicles_; }
  std::vector<std::string> vehicle_names() const;
  const VehicleSpec* vehicle_spec(const std::string& name) const;
  // The vehicle and mission files of an instance: its vehicle's, else the scenario's.
  const std::optional<ConfigNode>& vehicle_of(const ComponentConfig& c) const;
  const std::optional<ConfigNode>& mission_of(const ComponentConfig& c) const;
  // Fails at the scenario's (or the vehicle's) key when there is none.
  const ConfigNode& require_vehicle(const ComponentConfig& c) const;
  const ConfigNode& require_mission(const ComponentConfig& c) const;
  // The start of an instance's vehicle (`start:`), if it gives one.
  const VehicleSpec* spec_of(const ComponentConfig& c) const { return vehicle_spec(c.vehicle); }

  const std::vector<ComponentConfig>& instances() const { return instances_; }
  const ComponentConfig* instance(const std::string& name) const;
  const std::vector<Site>& sites() const { return sites_; }
  // `security: {keystore: DIR}` (docs/SECURITY.md), resolved; empty when the scenario names none.
  // A site's own keystore, if it names one, wins for the components of that site.
  const std::filesystem::path& keystore() const { return keystore_; }
  const Site* site(const std::string& name) const;
  const ConfigNode& root() const { return root_; }

  // Seed of an instance's own random stream: depends on the scenario seed and the id only, so
  // adding a component does not change the others' streams.
  std::uint64_t seed_for(const std::string& id) const;

 private:
  void load_instances(const ConfigNode& section, Role section_role, const ComponentKinds& kinds,
                      const std::string& vehicle = "");
  void load_vehicles(const ConfigNode& section, const ComponentKinds& kinds);
  void load_deploy(const ConfigNode& deploy);

  std::filesystem::path file_;
  ConfigNode root_;
  std::string name_;
  std::string description_;
  int domain_id_ = 0;
  Network network_ = Network::kLocal;
  std::uint64_t seed_ = 1;
  double duration_s_ = 0.0;
  std::string mode_;
  std::string clock_mode_ = "realtime";
  double clock_speed_ = 0.0;
  double clock_timeout_s_ = 10.0;
  std::optional<ConfigNode> world_, vehicle_, mission_;
  std::vector<VehicleSpec> vehicles_;
  std::vector<ComponentConfig> instances_;
  std::vector<std::string> implicit_;  // instances the loader added (the sources keeper)
  std::vector<Site> sites_;
  std::filesystem::path keystore_;
};

// Where an instance writes its files unless its section says otherwise: out/<scenario>, and for
// a fleet's vehicle out/<scenario>/<vehicle>; out/<fallback> without a scenario.
std::string output_dir_of(const ComponentConfig& c, const std::string& fallback);

}  // namespace devre
