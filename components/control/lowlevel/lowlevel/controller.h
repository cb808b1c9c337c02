#pragma once
// The low-level controller's core, without DDS: PID loops for depth, heading and surge (the paper
// used a PI for depth, P = 200, I = 1), and the allocation of the desired force and moment to
// propeller speeds through the thruster configuration matrix B of eq. 1.
//
// Generalised force tau = (X, Y, Z, K, M, N) in {G} [N, N m]; thrust of thruster i is
// f_i = gain_i * omega_i * |omega_i|, and tau = B f.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace devre::lowlevel_core {

// A PID loop with output limit and anti-windup: the integral is clamped so that the integral
// term alone never exceeds the limit, and it does not grow while the output is saturated in the
// direction of the error (conditional integration).
// Integral separation: the error is integrated only while |error| < integral_band, so that a
// large manoeuvre (a 90 degree turn) does not charge the integral it then has to unwind.
struct PidGains {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double output_limit = 1e9;  // |output| <= limit
  double integral_band = 1e300;
};

class Pid {
 public:
  explicit Pid(PidGains gains = {}) : g_(gains) {}
  // error = reference - measurement; rate = d(measurement)/dt (the D term acts on the
  // measurement, so set-point steps do not kick).
  double update(double error, double measurement_rate, double dt_s);
  void reset() { integral_ = 0.0; }
  double integral() const { return integral_; }
  const PidGains& gains() const { return g_; }

 private:
  PidGains g_;
  double integral_ = 0.0;
};

struct Thruster {
  std::string name;
  Eigen::Vector3d position_G_m;
  Eigen::Vector3d direction_G;  // unit
  double gain_n_per_radps2;
  double max_omega_radps;
};

// Least-squares allocation tau -> f = B^+ tau, then omega = sign(f) sqrt(|f| / gain).
// Thrusters are grouped by the body axis their thrust mostly points along; a group that would
// exceed its thrusters' limits is scaled down as a whole, so that the commanded direction of that
// group is kept and one axis saturating (surge) never takes thrust from another (heave).
class Allocator {
 public:
  explicit Allocator(std::vector<Thruster> thrusters);
  struct Result {
    Eigen::VectorXd omega_radps;
    Eigen::VectorXd thrust_n;
    bool saturated = false;
  };
  Result allocate(const Eigen::Matrix<double, 6, 1>& tau) const;
  // tau produced by the given propeller speeds.
  Eigen::Matrix<double, 6, 1> force_of(const Eigen::VectorXd& omega_radps) const;
  // The largest |force| the thrusters can give along each axis of tau, alone [N, N m].
  const Eigen::Matrix<double, 6, 1>& axis_limits() const { return axis_limits_; }
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& b() const { return b_; }
  std::size_t size() const { return thrusters_.size(); }

 private:
  std::vector<Thruster> thrusters_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> b_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> b_pinv_;
  std::vector<int> group_;  // dominant axis 0 x, 1 y, 2 z
  Eigen::Matrix<double, 6, 1> axis_limits_;
};

// Who commands the thrusters now: the operator's joystick, the automatic loops, or nobody (zero
// thrust, and why). A fresh teleop sample (younger than the teleop timeout) takes over from the
// loops; it commands only while its deadman is held. In teleop-only mode a missing teleop is zero
// thrust, never the loops. The loops need a fresh navigation estimate and a fresh set point.
enum class Authority { kTeleop, kAutomatic, kZero };

struct ArbiterInputs {
  bool teleop_only = false;
  std::optional<std::int64_t> teleop_age_ns;    // nullopt: no teleop sample ever
  bool deadman = false;                         // of the newest teleop sample
  std::optional<std::int64_t> nav_age_ns;       // nullopt: no navigation estimate ever
  std::optional<std::int64_t> setpoint_age_ns;  // nullopt: no set point ever
};

struct ArbiterTimeouts {
  std::int64_t teleop_ns = 300'000'000;
  std::int64_t nav_ns = 500'000'000;
  std::int64_t setpoint_ns = 2'000'000'000;
};

struct Arbitration {
  Authority authority;
  std::string why_zero;      // "" unless kZero
  bool nav_missing = false;  // kZero because the loops have no fresh navigation estimate
};

Arbitration arbitrate(const ArbiterInputs& in, const ArbiterTimeouts& timeouts);

}  // namespace devre::lowlevel_core
