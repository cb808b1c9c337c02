#pragma once
// The sensor subsystem's logical sensors (paper section 5.2.1), without DDS:
//   HeadingFilter  one logical heading and yaw-rate sensor from both compasses (Kalman filter)
//   DepthFilter    depth and depth rate from the pressure sensor (Kalman filter)
//   DeadReckoning  x, y from water speed and the fused heading
// Angles in degrees, heading in [0, 360) clockwise from north; {E} north-east-down.

#include <Eigen/Core>

#include <cstdint>

namespace devre::nav_core {

// Wraps to [0, 360) and to [-180, 180).
double wrap_360(double deg);
double wrap_180(double deg);

// A constant-rate model x = [value, rate] driven by white acceleration noise of spectral density
// q, measured in value with variance sigma^2. Predict and update run on measurement stamps.
class RateFilter {
 public:
  explicit RateFilter(double process_noise_density) : q_(process_noise_density) {}
  bool initialized() const { return initialized_; }
  // Starts the filter at a first measurement.
  void reset(double value, double value_var, double rate_var);
  void predict(double dt_s);
  // innovation = measured - predicted value (the caller wraps angles).
  void update_innovation(double innovation, double measurement_var);
  double value() const { return x_(0); }
  double rate() const { return x_(1); }
  const Eigen::Matrix2d& covariance() const { return p_; }
  void set_value(double v) { x_(0) = v; }

 private:
  double q_;
  bool initialized_ = false;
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
  std::int64_t stamp_ns_ = 0;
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
  std::int64_t stamp_ns_ = 0;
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
