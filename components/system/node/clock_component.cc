#include "clock_component.h"

#include "devre/builtin.h"

namespace devre {

void ClockComponent::configure(const ComponentConfig& config) {
  config.section.allow_keys({"rate_hz"});
  rate_hz_ = config.section.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
}

void ClockComponent::activate(Context& ctx) { writer_ = ctx.bus().writer(topics::kSimClock, ctx.identity()); }

void ClockComponent::step(Context& ctx) {
  system::Clock c;
  const std::int64_t now = ctx.now_ns();
  c.scenario_time_ns(now - ctx.clock().epoch_ns());
  c.epoch_ns(ctx.clock().epoch_ns());
  c.rate(ctx.clock().rate());
  c.lockstep(ctx.clock().lockstep());
  writer_.write_stamped(c, now);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::clock() { return std::make_unique<ClockComponent>(); }

}  // namespace devre
