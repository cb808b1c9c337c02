#include "devre/runtime/sources.h"

#include "devre/runtime/scenario.h"

namespace devre {

SourceMode from_idl(system::SourceMode mode) {
  switch (mode) {
    case system::SOURCE_MODE_REAL: return SourceMode::kReal;
    case system::SOURCE_MODE_VIRTUAL: return SourceMode::kVirtual;
    case system::SOURCE_MODE_REPLAY: return SourceMode::kReplay;
    case system::SOURCE_MODE_OFF: return SourceMode::kOff;
  }
  return SourceMode::kOff;
}

system::SourceMode to_idl(SourceMode mode) {
  switch (mode) {
    case SourceMode::kReal: return system::SOURCE_MODE_REAL;
    case SourceMode::kVirtual: return system::SOURCE_MODE_VIRTUAL;
    case SourceMode::kReplay: return system::SOURCE_MODE_REPLAY;
    case SourceMode::kOff: return system::SOURCE_MODE_OFF;
  }
  return system::SOURCE_MODE_OFF;
}

std::optional<SourceMode> parse_source_mode(const std::string& text) {
  const auto mode = value_named(kSourceModeNames, text);
  if (mode == SourceMode::kReplay) return std::nullopt;  // a replay is chosen in the scenario, with its file
  return mode;
}

bool SourceFollower::apply(const system::SourceSelection& selection) {
  if (selection.header().stamp_ns() <= newest_stamp_ns_) return false;
  newest_stamp_ns_ = selection.header().stamp_ns();
  for (const auto& e : selection.entries()) {
    if (e.device_id() == device_id_) {
      const SourceMode m = from_idl(e.mode());
      const bool changed = m != mode_;
      mode_ = m;
      return changed;
    }
  }
  return false;
}

void check_driver(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  if (config.source == SourceMode::kReal && !s.has("driver")) {
    s.fail("source", "source real needs a driver for the physical " + config.kind + " (add driver: {...})");
  }
  if (s.has("driver")) {
    s.fail("driver", "DEVRE has no hardware driver for a " + config.kind + " (drivers: compass, speed, depth, bottle, thrusters)");
  }
}

system::SourceSelection selection_of(const Scenario& scenario) {
  system::SourceSelection sel;
  sel.mode(scenario.mode().empty() ? "custom" : scenario.mode());
  for (const auto& i : scenario.instances()) {
    if (i.role != Role::kSensor && i.role != Role::kActuator) continue;
    system::SourceEntry e;
    e.device_id(i.name);
    e.mode(to_idl(i.source));
    sel.entries().push_back(e);
  }
  return sel;
}

}  // namespace devre
