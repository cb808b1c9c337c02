#pragma once
// What `devre emulate` emulates of a scenario: every sensor and the thrusters that have a
// driver: section, the vehicle file's dynamics and water, the Table 1 noise of each sensor (the
// emulator's own, not the virtual sensors' sections), the dynamics section's initial pose, a
// seed of its own from the scenario's.

#include "devre/runtime/scenario.h"
#include "hardware/emulator.h"

namespace devre {

// Throws ConfigError for a bad driver: or vehicle section.
hardware::EmulatorOptions emulator_options(const Scenario& scenario);

}  // namespace devre
