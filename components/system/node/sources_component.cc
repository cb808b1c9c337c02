#include "sources_component.h"

#include "devre/builtin.h"

#include "devre/runtime/log.h"

#include <algorithm>

#include "devre/runtime/fault_list.h"
#include "devre/runtime/scenario.h"

namespace devre {

void SourcesComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "schedule"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  if (config.scenario != nullptr) current_ = selection_of(*config.scenario);
  faults_ = config.scenario != nullptr ? faults::fault_list_of(*config.scenario) : system::FaultList{};
  schedule_.clear();
  next_ = 0;
  if (!s.has("schedule")) return;
  double previous_s = 0.0;
  for (const auto& item : s.child("schedule").items()) {
    item.allow_keys({"at_s", "set"});
    Change c;
    previous_s = item.number("at_s", Range::between(previous_s, 1e9));  // in order
    c.at_ns = s_to_ns(previous_s);
    for (const auto& entry : item.child("set").entries()) {
      const std::string& device = entry.first;  // named, not bound: the lambda below captures it
      const ConfigNode& mode = entry.second;
      const bool known = std::any_of(current_.entries().begin(), current_.entries().end(),
                                     [&](const auto& e) { return e.device_id() == device; });
      if (!known) mode.fail("", "no sensor or actuator '" + device + "' in the scenario");
      const auto m = parse_source_mode(mode.as_string());
      if (!m) mode.fail("", "unknown source '" + mode.as_string() + "' (allowed: real, virtual, off)");
      c.set.emplace_back(device, to_idl(*m));
    }
    schedule_.push_back(std::move(c));
  }
}

void SourcesComponent::activate(Context& ctx) {
  writer_ = ctx.bus().writer(topics::kSources, ctx.identity());
  reader_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  writer_.write(current_);
  current_stamp_ns_ = current_.header().stamp_ns();
  faults_writer_ = ctx.bus().writer(topics::kFaults, ctx.identity());
  faults_reader_ = ctx.bus().reader(topics::kFaults, 16, &ctx.wakeup());
  // Stamped at the run's start: a restarted keeper's scenario list never overrides one published
  // at run time, which the devices keep.
  faults_writer_.write_stamped(faults_, ctx.clock().epoch_ns());
  faults_stamp_ns_ = faults_.header().stamp_ns();
  start_ns_ = ctx.now_ns();
}

void SourcesComponent::step(Context& ctx) {
  // The scenario's scheduled changes (fault injection: a sensor falls silent at a given time).
  while (next_ < schedule_.size() && ctx.now_ns() - start_ns_ >= schedule_[next_].at_ns) {
    std::string changes;
    for (const auto& [device, mode] : schedule_[next_].set) {
      for (auto& e : current_.entries()) {
        if (e.device_id() == device) e.mode(mode);
      }
      changes += " " + device + "=" + to_string(from_idl(mode));
    }
    spdlog::info("{}: scheduled selection:{}", ctx.name(), changes);
    current_.mode("custom");
    writer_.write(current_);
    current_stamp_ns_ = current_.header().stamp_ns();
    ++next_;
  }
  for (auto& sel : reader_.take()) {
    if (sel.header().source_id() == ctx.name() || sel.header().stamp_ns() <= current_stamp_ns_) continue;
    std::string changes;
    for (const auto& e : sel.entries()) changes += " " + e.device_id() + "=" + to_string(from_idl(e.mode()));
    spdlog::info("{}: selection from {}:{}", ctx.name(), sel.header().source_id(), changes);
    current_ = sel;
    writer_.write(current_);  // re-stamped now, newer than the one adopted
    current_stamp_ns_ = current_.header().stamp_ns();
  }
  // The faults likewise: a newer list (`devre fault`, the console) is adopted and kept latched here.
  for (auto& list : faults_reader_.take()) {
    if (list.header().source_id() == ctx.name() || list.header().stamp_ns() <= faults_stamp_ns_) continue;
    spdlog::info("{}: faults from {}: {}", ctx.name(), list.header().source_id(), list.change());
    faults_ = list;
    faults_writer_.write(faults_);
    faults_stamp_ns_ = faults_.header().stamp_ns();
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::sources() { return std::make_unique<SourcesComponent>(); }

}  // namespace devre
