#pragma once
// dynamics: the MMVVE's dynamic model (paper section 3.2.1) as a component.
//
//   reads   sim/thrusters (propeller speeds applied by the actuators)
//   writes  sim/state (truth: pose, velocity, acceleration), sim/clock
//   params  publish_rate_hz     sim/state and sim/clock rate [Hz], default 50
//           command_timeout_s   applied speeds older than this count as zero [s], default 0.5
//           initial_position_m  [x, y, z] in {E}, default [0, 0, 0]
//           initial_orientation_deg [roll, pitch, yaw], default [0, 0, 0]
// Steps at the vehicle file's dt_s in real time: each loop integrates the steps that wall time
// asks for (at most max_catch_up_steps, the rest counted as overruns), holding the latest command.
// A command that is not finite or has the wrong number of thrusters is rejected and counted.

#include <optional>

#include "devre/runtime/component.h"
#include "dynamics/vehicle_model.h"

namespace devre {

class DynamicsComponent final : public Component {
 public:
  void configure(const ComponentConfig& config) override;
  void activate(Context& ctx) override;
  void step(Context& ctx) override;
  void shutdown() override;
  double rate_hz() const override { return 1.0 / params_->dt_s; }

  static constexpr int kMaxCatchUpSteps = 20;

 private:
  void publish(Context& ctx);

  std::optional<dynamics::VehicleParams> params_;
  std::optional<dynamics::VehicleModel> model_;
  dynamics::DynamicsState state_;
  dynamics::Vector6d eta0_ = dynamics::Vector6d::Zero();
  double publish_rate_hz_ = 50.0;
  std::int64_t command_timeout_ns_ = 500'000'000;

  dynamics::ThrusterVector command_ = dynamics::ThrusterVector::Zero();
  std::int64_t command_seen_ns_ = 0;
  bool command_stale_ = true;
  std::int64_t start_ns_ = 0;
  std::int64_t next_publish_ns_ = 0;
  std::int64_t dt_ns_ = 0;
  std::uint64_t skipped_steps_ = 0;

  Reader<sim::AppliedThrusters> thrusters_in_;
  Writer<sim::State> state_out_;
  Writer<system::Clock> clock_out_;
};

}  // namespace devre
