#pragma once
// The run's faults on the bus (system/faults): a scenario's faults as a list, a device's own
// entries out of one. Header only, like scenario_faults.h: the fault core (faults/faults.h) links
// no DDS, and this is its meeting point with the topic's type.

#include <string>
#include <vector>

#include "devre/runtime/log.h"

#include "devre/runtime/component.h"
#include "devre/runtime/reader.h"
#include "devre/runtime/scenario_faults.h"
#include "devre/units.h"
#include "system.h"

namespace devre::faults {

inline system::FaultEntry to_entry(const Fault& f, const std::string& origin) {
  system::FaultEntry e;
  e.device(f.device);
  e.kind(to_string(f.kind));
  e.start_ns(f.start_ns);
  e.end_ns(f.end_ns);
  e.value(f.value);
  e.thruster(f.thruster);
  e.origin(origin);
  return e;
}

// Fault times are scenario times, from the start; a device's readings and commands carry its
// clock's stamps, which in real time count from the Unix epoch (Clock::epoch_ns). A device moves
// its faults onto its clock's stamps with this (epoch 0 in lockstep: nothing moves).
inline std::vector<Fault> on_clock(std::vector<Fault> faults, std::int64_t epoch_ns) {
  for (auto& f : faults) {
    f.start_ns += epoch_ns;
    if (f.end_ns != kForever) f.end_ns += epoch_ns;
  }
  return faults;
}

// The scenario's faults, as the `sources` service publishes them at the start.
inline system::FaultList fault_list_of(const Scenario& scenario) {
  system::FaultList list;
  if (const auto section = scenario.root().find("faults")) {
    for (const auto& f : read_faults(*section, scenario_devices(scenario))) list.faults().push_back(to_entry(f, "scenario"));
  }
  return list;
}

// The entries of `list` that name `device`, as faults; an entry the device cannot take (its kind,
// its parameter, its thruster; faults::refusal) goes to `refused` with the reason, not to the
// result.
inline std::vector<Fault> faults_of(const system::FaultList& list, const std::string& device, Device cls,
                                    int thrusters, std::vector<std::string>& refused) {
  std::vector<Fault> mine;
  for (const auto& e : list.faults()) {
    if (e.device() != device) continue;
    const auto kind = parse_kind(e.kind());
    if (!kind) {
      refused.push_back("unknown kind '" + e.kind() + "'");
      continue;
    }
    Fault f;
    f.device = e.device();
    f.kind = *kind;
    f.start_ns = e.start_ns();
    f.end_ns = e.end_ns();
    f.value = e.value();
    f.thruster = e.thruster();
    if (const std::string why = refusal(f, cls, thrusters); !why.empty()) {
      refused.push_back(describe(f) + ": " + why);
      continue;
    }
    mine.push_back(f);
  }
  return mine;
}

// A device follows system/faults: of the lists newer than `newest_stamp_ns`, the newest sets the
// faults of its fault layer `layer` (ReadingFaults or ThrusterFaults), moved onto the clock's
// stamps; an entry it cannot apply is rejected and counted, with why; a change is logged. True if
// the layer's faults changed.
template <typename Layer>
bool follow(Context& ctx, Reader<system::FaultList>& in, std::int64_t& newest_stamp_ns, Device cls, int thrusters,
            Layer& layer) {
  bool changed = false;
  for (const auto& list : in.take()) {
    if (list.header().stamp_ns() <= newest_stamp_ns) continue;  // the newest list is in force
    newest_stamp_ns = list.header().stamp_ns();
    std::vector<std::string> refused;
    const auto plain = faults_of(list, ctx.name(), cls, thrusters, refused);  // in scenario times
    for (const auto& why : refused) ctx.reject(in.topic(), "faults." + ctx.name(), "refused: " + why);
    auto mine = on_clock(plain, ctx.clock().epoch_ns());
    if (mine == layer.faults()) continue;
    std::string now;
    for (const auto& f : plain) now += (now.empty() ? "" : "; ") + describe(f);
    spdlog::info("{}: faults now {} ({})", ctx.name(), now.empty() ? "none" : now,
                 list.change().empty() ? list.header().source_id() : list.change());
    layer.replace(std::move(mine));
    changed = true;
  }
  return changed;
}

}  // namespace devre::faults
