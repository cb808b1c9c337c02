#pragma once
// dynamics: the MMVVE's dynamic model (paper section 3.2.1) as a component.
//
//   reads   sim/thrusters (propeller speeds applied by the actuators); in a fleet, the other
//           vehicles' sim/state
//   writes  sim/state (truth: pose, velocity, acceleration); in real time also sim/clock (in
//           lockstep the host's clock master publishes it); sim/contact when the hull meets the
//           world's terrain
//   params  publish_rate_hz     loop and sim/state rate [Hz], default 50
//           command_timeout_s   applied speeds older than this count as zero [s], default 0.5
//           initial_position_m  [x, y, z] in {E}, default [0, 0, 0]
//           initial_orientation_deg [roll, pitch, yaw], default [0, 0, 0]
//           disturbance         the sea's slowly varying force on the hull (dynamics/disturbance.h),
//                               default none: {force_sd_n: [X, Y, Z] N, moment_sd_nm: [K, M, N] N m,
//                               time_constant_s: T (default 10)}, in {G}, from the instance's seed
// Each loop integrates the model in steps of the vehicle file's dt_s up to the scenario clock's
// now, holding the latest command, then publishes the state stamped with the simulated instant.
// In real time a loop that falls behind by more than kMaxCatchUpS (0.25 s) integrates only that much
// and skips the rest: the state's time jumps to now (stamps never drift from the scenario
// clock) and the skipped time is reported on system/health (skipped_s) and sim/clock
// (skipped_ns). A model step that diverges (non-finite state) puts the component in FAULT for
// good and it stops publishing. A command that is not finite or has the wrong number of
// thrusters is rejected and counted.
// The simulated vehicle moves only while the thrusters that drive it are virtual (system/sources):
// when every actuator of the scenario is real (real and hybrid mode: the vehicle, or the
// emulator, is in the water), it idles, writing no sim/state (a real vehicle's truth, e.g. the
// emulator's, may be on sim/state then) and only the clock in real time.
// With a world in the scenario the hull (the corners and face centres of its envelope box) meets
// its terrain: a step that would take a hull point below the bottom or into the pier is undone
// horizontally (a wall: surge and sway stopped) or vertically (the bottom: heave stopped), or
// both, so the vehicle stops at the face; each contact that begins is logged, counted and written
// on sim/contact. In a fleet (the scenario's `vehicles:`) each vehicle has its dynamics; each reads
// the others' sim/state, and its hull meeting another's is a contact too ("hull of bravo"): the
// move is undone and the hull stopped, as at a wall. A fleet's vehicle starts at its `start:`.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/node.h"
#include "devre/runtime/sources.h"
#include "dynamics/disturbance.h"
#include "dynamics/hull.h"
#include "other_vehicles.h"
#include "dynamics/vehicle_model.h"
#include "world/height_map.h"

namespace devre {

class DynamicsComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void shutdown() override;
  double rate_hz() const override { return publish_rate_hz_; }

  // Real time: at most this much scenario time is integrated in one loop [s].
  static constexpr double kMaxCatchUpS = 0.25;

 private:
  void publish(Context& ctx);
  void publish_clock(Context& ctx, std::int64_t stamp);
  // True while any actuator of the scenario is virtual (or there are none).
  bool simulating(Context& ctx);
  // After a step from `before`: keeps the hull out of the terrain; returns the surface it met.
  std::optional<std::string> contact(const dynamics::Vector6d& before);
  bool in_terrain(const dynamics::Vector6d& eta) const;

  std::optional<dynamics::VehicleParams> params_;
  std::optional<dynamics::VehicleModel> model_;
  std::optional<dynamics::DisturbanceParams> disturbance_params_;
  std::optional<dynamics::Disturbance> disturbance_;
  std::uint64_t seed_ = 1;
  dynamics::DynamicsState state_;
  dynamics::Vector6d eta0_ = dynamics::Vector6d::Zero();
  double publish_rate_hz_ = 50.0;
  std::int64_t command_timeout_ns_ = 500'000'000;

  dynamics::ThrusterVector command_ = dynamics::ThrusterVector::Zero();
  std::int64_t command_seen_ns_ = 0;
  bool command_stale_ = true;
  std::int64_t start_ns_ = 0;
  std::int64_t sim_ns_ = 0;      // the instant the state stands for, since start [ns]
  std::int64_t dt_ns_ = 0;
  std::int64_t skipped_ns_ = 0;  // scenario time skipped in real time [ns]
  bool diverged_ = false;

  std::shared_ptr<const world::HeightMap> terrain_;
  std::optional<dynamics::HullBox> hull_;
  OtherVehicles others_;
  bool in_contact_ = false;
  Eigen::Vector3d contact_at_ = Eigen::Vector3d::Zero();  // where the contact in force was last met
  static constexpr double kContactLeftM = 0.1;            // it ends once the hull is this far from it
  std::uint64_t contacts_ = 0;
  Writer<sim::Contact> contact_out_;
  Reader<sim::AppliedThrusters> thrusters_in_;
  Writer<sim::State> state_out_;
  Writer<system::Clock> clock_out_;
  Reader<system::SourceSelection> sources_in_;
  std::vector<SourceFollower> actuators_;  // the scenario's actuators, as selected
  bool idle_ = false;
};

}  // namespace devre
