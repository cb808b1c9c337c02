#pragma once
// clock: publishes the scenario clock.
//   writes  sim/clock (system::Clock) at rate_hz
//   params  rate_hz  publication rate [Hz], default 10, (0, 1000]
// In real-time runs it is the clock source of a scenario that has no dynamics engine (a real
// vehicle); with lockstep the dynamics engine takes this role.

#include "devre/runtime/component.h"

namespace devre {

class ClockComponent final : public Component {
 public:
  void configure(const ComponentConfig& config) override;
  void activate(Context& ctx) override;
  void step(Context& ctx) override;

 private:
  Writer<system::Clock> writer_;
};

}  // namespace devre
