#include "system/sources_component.h"

#include <spdlog/spdlog.h>

#include "devre/runtime/scenario.h"

namespace devre {

void SourcesComponent::configure(const ComponentConfig& config) {
  config.section.allow_keys({"rate_hz"});
  rate_hz_ = config.section.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  if (config.scenario != nullptr) current_ = selection_of(*config.scenario);
}

void SourcesComponent::activate(Context& ctx) {
  writer_ = ctx.bus().writer(topics::kSources, ctx.identity());
  reader_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  writer_.write(current_);
  current_stamp_ns_ = current_.header().stamp_ns();
}

void SourcesComponent::step(Context& ctx) {
  for (auto& sel : reader_.take()) {
    if (sel.header().source_id() == ctx.name() || sel.header().stamp_ns() <= current_stamp_ns_) continue;
    std::string changes;
    for (const auto& e : sel.entries()) changes += " " + e.device_id() + "=" + to_string(from_idl(e.mode()));
    spdlog::info("{}: selection from {}:{}", ctx.name(), sel.header().source_id(), changes);
    current_ = sel;
    writer_.write(current_);  // re-stamped now, newer than the one adopted
    current_stamp_ns_ = current_.header().stamp_ns();
  }
}

void SourcesComponent::shutdown() {
  writer_.reset();
  reader_.reset();
}

}  // namespace devre
