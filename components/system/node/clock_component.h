#pragma once
// clock: publishes the scenario clock.
//   writes  sim/clock (system::Clock) at rate_hz
//   params  rate_hz  publication rate [Hz], default 10, (0, 1000]
// In real-time runs it is the clock source of a scenario that has no dynamics engine (a real
// vehicle); with lockstep the dynamics engine takes this role.

#include "devre/runtime/node.h"

namespace devre {

class ClockComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  Writer<system::Clock> writer_;
};

}  // namespace devre
