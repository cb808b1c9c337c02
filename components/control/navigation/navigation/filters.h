#pragma once
// The sensor subsystem's logical sensors (paper section 5.2.1), without DDS:
//   HeadingFilter  one logical heading and yaw-rate sensor from both compasses (Kalman filter)
//   DepthFilter    depth and depth rate from the pressure sensor (Kalman filter)
//   DeadReckoning  x, y from water speed and the fused heading
// Angles in degrees, heading in [0, 360) clockwise from north; {E} north-east-down.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace devre::nav_core {

// A constant-rate model x = [value, rate] driven by white acceleration noise of spectral density
// q, measured in value with variance sigma^2. Predict and update run on measurement stamps: the
// filter is as of the latest stamp it has seen, and a late measurement is fused as of then.
class RateFilter {
 public:
  explicit RateFilter(double process_noise_density) : q_(process_noise_density) {}
  bool initialized() const { return initialized_; }
  // Starts the filter at a first measurement, taken at stamp_ns.
  void reset(std::int64_t stamp_ns, double value, double value_var, double rate_var);
  // Predicts to a measurement's stamp (not back from a later one).
  void predict_to(std::int64_t stamp_ns);
  // A copy predicted to stamp_ns, the filter unchanged.
  RateFilter at(std::int64_t stamp_ns) const;
  // innovation = measured - predicted value (the caller wraps angles).
  void update_innovation(double innovation, double measurement_var);
  double value() const { return x_(0); }
  double rate() const { return x_(1); }
  const Eigen::Matrix2d& covariance() const { return p_; }
  void set_value(double v) { x_(0) = v; }

 private:
  void predict(double dt_s);

  double q_;
  bool initialized_ = false;
  std::int64_t stamp_ns_ = 0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Identity();
};

// Heading from any number of compasses, each with its known bias and noise; handles 0/360.
class HeadingFilter {
 public:
  explicit HeadingFilter(double process_noise_deg2ps3 = 4.0) : f_(process_noise_deg2ps3) {}
  // A compass reading taken at stamp_ns, already stripped of its bias.
  void update(std::int64_t stamp_ns, double heading_deg, double sigma_deg);
  // The estimate predicted to stamp_ns (without changing the filter).
  struct Estimate {
    double heading_deg, yaw_rate_degps, heading_var_deg2, yaw_rate_var, cov_heading_rate;
  };
  Estimate at(std::int64_t stamp_ns) const;
  bool initialized() const { return f_.initialized(); }

 private:
  RateFilter f_;
};

// The vehicle's sway-yaw dynamics at surge speed u, for model-aided heading (from the vehicle
// file; Fossen's coefficients as positive magnitudes):
//   (m - Y_vdot) v' = -(Y_v + Y_uv |u| + Y_vv |v|) v - (m - X_udot) u r
//   (Izz - N_rdot) r' = N_thrust - (N_r + N_ur |u| + N_rr |r|) r - (X_udot - Y_vdot) u v
//   N_thrust = sum_i moment_i * omega_i |omega_i|,
// the sway-yaw coupling being the centripetal force of the turn and the Munk moment of the
// sideslip it causes (about a fifth of the yaw damping at 1.2 m/s);
// with each propeller's speed following its command within its speed and acceleration limits,
// as the actuators and the dynamics model do.
struct YawModel {
  double inertia_kgm2 = 1.0;             // Izz + added inertia, about the reference point
  double damping_linear_nms = 0.0;       // N_r  [N m s/rad]
  double damping_lift_kgm = 0.0;         // N_ur [N m s/rad per m/s of surge]
  double damping_quadratic_nms2 = 0.0;   // N_rr [N m s^2/rad^2]
  double sway_mass_kg = 1.0;             // m - Y_vdot
  double surge_mass_kg = 1.0;            // m - X_udot
  double munk_kg = 0.0;                  // X_udot - Y_vdot (the yaw moment per u v)
  double sway_linear_nspm = 0.0;         // Y_v
  double sway_lift_kgpm = 0.0;           // Y_uv
  double sway_quadratic_kgpm = 0.0;      // Y_vv
  struct Propeller {
    double moment_nm_per_radps2;         // yaw moment per omega |omega| (gain times lever)
    double max_omega_radps;
    double max_slew_radps2;
  };
  std::vector<Propeller> propellers;     // in command order
};

// Heading and yaw rate from the compasses, predicted through the vehicle's yaw dynamics driven by
// the commanded propeller speeds (GARBI has no gyro; its commands are on the bus). State
// [heading, yaw rate, yaw acceleration bias] (the bias takes up what the model lacks: an
// asymmetry, a current, the sway-yaw coupling of a turn). Process noise: white acceleration of
// spectral density rate_noise on the yaw rate (model error), random walk bias_noise on the bias.
// The compasses correct it; a commanded turn shows in the estimate at once instead of after the
// lag of a filter that must first see the heading move.
class ModelHeadingFilter {
 public:
  ModelHeadingFilter(YawModel model, double rate_noise_deg2ps3, double bias_noise_deg2ps5);
  // Commanded propeller speeds from stamp_ns on (in command order; extra entries are ignored,
  // missing ones are 0).
  void command(std::int64_t stamp_ns, const std::vector<double>& omega_radps);
  // Surge speed through the water [m/s] (for the lift term), held until the next call.
  void speed(double surge_mps) { surge_mps_ = surge_mps; }
  void update(std::int64_t stamp_ns, double heading_deg, double sigma_deg);
  using Estimate = HeadingFilter::Estimate;
  Estimate at(std::int64_t stamp_ns) const;
  bool initialized() const { return initialized_; }
  double bias_degps2() const;

 private:
  struct Command {
    std::int64_t stamp_ns;
    std::vector<double> omega_radps;
  };
  void propagate(std::int64_t to_ns);
  void integrate(double dt_s);

  YawModel model_;
  double q_rate_, q_bias_;  // rad^2/s^3, rad^2/s^5
  bool initialized_ = false;
  std::int64_t stamp_ns_ = 0;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // heading [rad], yaw rate [rad/s], bias [rad/s^2]
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Identity();
  std::vector<double> omega_, target_;  // propeller speeds now, commanded now
  std::vector<Command> pending_;        // commands after stamp_ns_, by stamp
  double surge_mps_ = 0.0;
  double sway_mps_ = 0.0;  // predicted by the model (not measured), not part of the covariance
};

// Depth from pressure-derived depth measurements.
class DepthFilter {
 public:
  explicit DepthFilter(double process_noise_m2ps3 = 0.05) : f_(process_noise_m2ps3) {}
  void update(std::int64_t stamp_ns, double depth_m, double sigma_m);
  struct Estimate {
    double depth_m, rate_mps, depth_var_m2;
  };
  Estimate at(std::int64_t stamp_ns) const;
  bool initialized() const { return f_.initialized(); }

 private:
  RateFilter f_;
};

// Integrates speed through the water along the fused heading (no current known: the paper's
// x-position logical sensor). Position covariance grows with the speed and heading variances.
class DeadReckoning {
 public:
  void reset(double x_m, double y_m);
  void advance(double dt_s, double speed_mps, double speed_var, double heading_deg, double heading_var_deg2);
  double x_m() const { return x_m_; }
  double y_m() const { return y_m_; }
  const Eigen::Matrix2d& covariance() const { return p_; }

 private:
  double x_m_ = 0.0, y_m_ = 0.0;
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Zero();
};

}  // namespace devre::nav_core
