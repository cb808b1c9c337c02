#pragma once
// Source selection (system/sources): which publisher of each sensor and actuator is enabled,
// real, virtual or none. The scenario gives the initial selection; the console or
// `devre source` change it at run time by publishing a complete new selection. Of all the
// selections seen, the one with the newest header stamp is in force.

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "devre/runtime/component.h"

namespace devre {

SourceMode from_idl(system::SourceMode mode);
system::SourceMode to_idl(SourceMode mode);
// Parses "real" / "virtual" / "off"; nullopt otherwise.
std::optional<SourceMode> parse_source_mode(const std::string& text);

// One device's view of the selection: its mode in force, following system/sources.
class SourceFollower {
 public:
  SourceFollower(std::string device_id, SourceMode initial) : device_id_(std::move(device_id)), mode_(initial) {}

  // Applies `selection` if it is newer than every one applied before and names this device.
  // Returns true if the mode changed.
  bool apply(const system::SourceSelection& selection);
  SourceMode mode() const { return mode_; }
  // Puts the mode back (a device that cannot follow a selection it was given), keeping what was
  // applied so that an older selection is still refused.
  void revert(SourceMode mode) { mode_ = mode; }
  const std::string& device_id() const { return device_id_; }

 private:
  std::string device_id_;
  SourceMode mode_;
  std::int64_t newest_stamp_ns_ = std::numeric_limits<std::int64_t>::min();
};

// For a device kind that has no hardware driver (the sonar): `source: real` and a `driver` key
// are errors. Devices with drivers read theirs with bridge/hardware's driver_section(). Throws
// ConfigError.
void check_driver(const ComponentConfig& config);

// The selection of a whole scenario, as the `sources` service publishes it.
system::SourceSelection selection_of(const Scenario& scenario);

}  // namespace devre
