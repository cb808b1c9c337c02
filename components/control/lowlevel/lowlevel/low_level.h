#pragma once
// The low-level controller as one pure core, without DDS: its parameters (read and checked in one
// place), its state (the four loops and the allocator) and one step from its inputs to the
// propeller speeds. The lowlevel component only reads its topics into LowLevelInputs, calls
// step() and writes the result (node/lowlevel_component.h documents the keys).
//
// A step: the arbiter (controller.h) decides who commands; the loops start afresh whenever they
// do not have the thrusters; in automatic mode each active axis of the set point gets its loop
// (depth: PID on the depth error, D on the depth rate; heading: the error the short way round, D
// on the yaw rate; surge: the hull's drag at the set speed fed forward plus a PI; sway: open loop,
// only with a lateral thruster) and an inactive axis no thrust; teleop scales each axis demand to
// that axis' full force. The generalised force goes to the allocator.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "dynamics/vehicle_params.h"
#include "lowlevel/controller.h"

namespace devre::lowlevel_core {

enum class Mode {
  kAuto,       // set points; a fresh teleop with its deadman held overrides them
  kTeleop,     // teleop only: set points ignored
  kSetpoints,  // set points only: teleop ignored (assisted teleoperation goes through the reactive layer)
};

struct LowLevelParams {
  Mode mode = Mode::kAuto;
  PidGains depth{200.0, 1.0, 0.0};                  // N per m of depth error (paper: P 200, I 1)
  PidGains heading{3.0, 0.05, 2.5, 1e9, 10.0};      // N m per deg (docs/CONTROL.md)
  PidGains surge{150.0, 20.0, 0.0, 1e9, 0.1};       // N per m/s, on top of the drag feed-forward
  PidGains sway{150.0, 0.0, 0.0};                   // open loop: no sway speed is measured
  bool surge_feedforward = true;
  ArbiterTimeouts timeouts;
  double surge_drag_linear = 0.0, surge_drag_quadratic = 0.0;  // X_u [N s/m], X_uu [N s^2/m^2]
  std::vector<Thruster> thrusters;

  // The component's section (every key checked, ConfigErrors at the key) and the vehicle file's
  // surge drag and thrusters. Does not read rate_hz (the node's).
  static LowLevelParams from_config(const ConfigNode& section, const dynamics::VehicleParams& vehicle);
  static std::vector<std::string> config_keys();  // the section's keys, rate_hz included
};

struct SetpointInput {
  bool depth_active = false, heading_active = false, surge_active = false, sway_active = false;
  double depth_m = 0.0, heading_deg = 0.0, surge_mps = 0.0, sway_mps = 0.0;
};
struct NavInput {
  double depth_m = 0.0, depth_rate_mps = 0.0, heading_deg = 0.0, yaw_rate_degps = 0.0, speed_mps = 0.0;
};
struct TeleopInput {
  bool deadman = false;
  double surge = 0.0, sway = 0.0, heave = 0.0, yaw = 0.0;  // each in [-1, 1] of the axis' full force
};

// The newest sample of each input and its age; nullopt: never received.
struct LowLevelInputs {
  std::optional<SetpointInput> setpoint;
  std::int64_t setpoint_age_ns = 0;
  std::optional<NavInput> nav;
  std::int64_t nav_age_ns = 0;
  std::optional<TeleopInput> teleop;
  std::int64_t teleop_age_ns = 0;
};

struct LowLevelOutput {
  Eigen::VectorXd omega_radps;  // one per thruster, in the vehicle file's order
  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();  // asked of the allocator
  Authority authority = Authority::kZero;
  std::string why_zero;  // "" unless zero thrust
  bool fault = false;    // zero thrust because navigation is missing while there is a set point
};

class LowLevel {
 public:
  explicit LowLevel(LowLevelParams params);
  LowLevelOutput step(const LowLevelInputs& in, double dt_s);
  // Zero propeller speeds for every thruster.
  Eigen::VectorXd stop() const;
  const LowLevelParams& params() const { return params_; }
  const Allocator& allocator() const { return allocator_; }

 private:
  void reset_loops();
  LowLevelParams params_;
  Allocator allocator_;
  Pid depth_, heading_, surge_, sway_;
};

}  // namespace devre::lowlevel_core
