#pragma once
// thrusters: the virtual actuators (paper section 5.2.2): the propellers of the vehicle file.
//
//   reads   actuators/thrusters (set points, safety profile), system/sources, system/faults,
//           safety/status (when the scenario has a safety supervisor)
//   writes  sim/thrusters (applied propeller speeds, to the dynamics engine)
//   params  rate_hz             [Hz], default 50
//           command_timeout_s   lockstep: set points older than this (scenario time) stop the
//                               propellers [s], default 0.25; in real time the safety profile's
//                               deadline (250 ms) and liveliness (0.5 s) decide
//           safety_timeout_s    with a safety supervisor in the scenario: its status older than
//                               this (scenario time) stops the propellers [s], default 1
// With a supervisor, the propellers stop at SAFETY_EMERGENCY, and also when its status stops
// coming (the supervisor died): a vehicle nobody watches does not drive (docs/SAFETY.md).
// Each propeller follows its set point within max_omega_radps and at most max_slew_radps2
// (vehicle file); `limited` (sim/thrusters) says where the applied speed is not the set point:
// clipped to the top speed, or still slewing towards it. When set points stop arriving,
// the targets go to zero and health says why. While its source is `virtual` it publishes the
// applied speeds on sim/thrusters; while `real`, its driver (`driver:` {port, baud, timeout_s,
// watchdog_s}; bridge/hardware) sends the limited set points (zero when stopped) to the thruster
// board as command frames at every step, and the board's status frames (applied speeds, its own
// watchdog) come back into health.

#include <limits>
#include <memory>
#include <optional>

#include "actuators/propellers.h"
#include "devre/runtime/node.h"
#include "devre/runtime/sources.h"
#include "device_driver.h"
#include "faults/faults.h"

namespace devre {

class ThrustersComponent final : public Component {
  DEVRE_NODE_HOOKS;
  // The low level's command: data-triggered propellers apply each at once.
  std::vector<std::string> driving_inputs() const override { return {std::string(topics::kThrusterCommand.info.name)}; }
  void shutdown() override;

 private:
  std::int64_t timeout_ns_ = 250'000'000;
  std::vector<actuators_core::PropellerLimits> limits_;
  std::optional<actuators_core::Propellers> propellers_;
  std::int64_t target_seen_ns_ = 0;
  std::vector<double> commanded_;  // the last valid command [rad/s]
  faults::ThrusterFaults faults_;  // the scenario's faults of the thrusters (faults/faults.h)
  void follow_faults(Context& ctx);
  void follow_safety(Context& ctx, std::int64_t now);
  Reader<system::FaultList> faults_in_;
  std::int64_t faults_stamp_ns_ = std::numeric_limits<std::int64_t>::min();
  bool supervised_ = false;        // the scenario has a safety supervisor
  std::int64_t safety_timeout_ns_ = 1'000'000'000;
  std::int64_t safety_seen_ns_ = 0;
  safety::SafetyLevel safety_level_ = safety::SAFETY_OK;  // the supervisor's, as last read
  bool emergency_ = false;         // SAFETY_EMERGENCY in force, or the supervisor silent
  std::string emergency_why_;
  Reader<safety::SafetyStatus> safety_in_;
  bool in_fault_ = false;
  std::uint64_t silence_seen_ = 0;  // deadlines missed + liveliness lost, as last seen
  bool silent_ = false;
  std::int64_t last_ns_ = 0;
  bool stopped_ = true;
  std::optional<SourceFollower> source_;
  std::optional<hardware::DriverConfig> driver_config_;
  std::unique_ptr<ThrusterDriver> driver_;
  bool watchdog_reported_ = false;

  Reader<actuators::ThrusterCommand> in_;
  Reader<system::SourceSelection> sources_;
  Writer<sim::AppliedThrusters> out_;
};

}  // namespace devre
