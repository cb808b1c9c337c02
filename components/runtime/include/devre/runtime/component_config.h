#pragma once
// What a scenario says about a component instance, without DDS: its role, its source, its
// configuration section, and the catalogue of kinds a scenario may name. The scenario parser
// (scenario.h) and every core library can use it without linking Fast DDS; the component model
// itself (component.h) builds on it.

#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "devre/names.h"

namespace devre {

class Scenario;

// What a component is in the system. It decides the scenario section an instance lives in and
// the header.source of what it writes.
enum class Role {
  kControl,   // control software, the same in real and virtual runs (writes SOURCE_REAL)
  kModel,     // part of the simulator: dynamics, world service (writes SOURCE_VIRTUAL)
  kSensor,    // a sensor; real or virtual publisher chosen per scenario
  kActuator,  // an actuator; real or virtual chosen per scenario
};
inline constexpr EnumName<Role> kRoleNames[] = {
    {Role::kControl, "control"}, {Role::kModel, "model"}, {Role::kSensor, "sensor"}, {Role::kActuator, "actuator"}};
inline const char* to_string(Role role) { return name_of(kRoleNames, role); }

// The source selected for a sensor or actuator instance.
// kReplay: the device's samples come from a recording (scenario `source: replay` + `file:`).
enum class SourceMode { kOff, kReal, kVirtual, kReplay };
inline constexpr EnumName<SourceMode> kSourceModeNames[] = {
    {SourceMode::kOff, "off"}, {SourceMode::kReal, "real"}, {SourceMode::kVirtual, "virtual"}, {SourceMode::kReplay, "replay"}};
inline const char* to_string(SourceMode mode) { return name_of(kSourceModeNames, mode); }

// Which participant profile to use (idl/qos/profiles.xml).
enum class Network {
  kLocal,    // this machine only: loopback UDP + shared memory
  kLab,      // several machines: default transports, multicast or a discovery server
  kProcess,  // every participant of the run in this one process (a lockstep `devre run`): their
             // data goes from writer to reader inside the process, so no shared memory; loopback
             // UDP for discovery and for tools in other processes. Chosen by the host, never by a
             // scenario.
};

// Parses "local" / "lab" (a scenario's `network:`); throws std::invalid_argument otherwise.
Network parse_network(const std::string& name);

// When an instance steps: the reserved `step:` key of its section (docs/ARCHITECTURE.md, "Data-
// triggered steps"). `step: period` (the default) steps at rate_hz; `step: data` steps on every
// sample of the component's driving inputs (Component::driving_inputs) and, when none has come
// for `watchdog_s`, once without one (so a lost sensor is still noticed).
struct StepPolicy {
  enum class On { kPeriod, kData };
  On on = On::kPeriod;
  double watchdog_s = 0.0;  // kData: 0 = two periods of the component's rate_hz
  bool data() const { return on == On::kData; }
};

// Everything a component gets to configure itself.
struct ComponentConfig {
  std::string name;          // instance name, unique in the scenario ("compass1"; in a fleet's
                             // vehicle, qualified by it: "alpha/compass1")
  std::string vehicle;       // the fleet's vehicle it belongs to (scenario `vehicles:`); "" for
                             // none: a one-vehicle scenario, or what the fleet shares
  std::string kind;          // registered kind ("compass")
  Role role = Role::kControl;
  SourceMode source = SourceMode::kVirtual;  // sensors and actuators only
  StepPolicy step{};         // its `step:` key
  ConfigNode section;        // the instance's own section (reserved keys already accepted)
  const Scenario* scenario = nullptr;
};

// The topics an instance of a kind writes and reads: its ports, declared once beside the kind
// (components/registry.cc). Entries are topic names of the contract or fnmatch(3) patterns ("*":
// any topic, for the recorder and the console). The bus refuses an endpoint outside them
// (Participant::set_ports), and the keystore's permissions are drawn from them
// (docs/SECURITY.md): what a component may do on the bus is what its kind says, in one place.
struct Ports {
  std::vector<std::string> writes;
  std::vector<std::string> reads;
  bool allows_write(const std::string& topic) const;
  bool allows_read(const std::string& topic) const;
  // Both lists of `other` added (no duplicates).
  Ports& merge(const Ports& other);
};

// A kind of component a scenario may name.
struct KindInfo {
  std::string kind;
  Role role;
  std::string summary;
  Ports ports;
};

// The kinds a scenario may name (the component registry is one; a test may have its own).
class ComponentKinds {
 public:
  virtual ~ComponentKinds() = default;
  virtual const KindInfo* find_kind(const std::string& kind) const = 0;
  virtual std::vector<std::string> kinds(Role role) const = 0;
};

}  // namespace devre
