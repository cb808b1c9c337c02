#pragma once
// The logical-sensor layer as one object, without DDS: physical sensor readings in (each with
// its id, stamp and value), the navigation estimate out; calibration of the zero-depth pressure
// and of the dead-reckoning origin. The navigation component is the DDS shell around it.
//
// Each physical sensor has a known bias (removed) and noise (its weight), Table 1 by default.
// A speed sensor silent for longer than stale_after_ns drops out of the fusion. Every physical
// sensor that has read is watched (one never heard is not known to exist: the configured sets
// default to Table 1's, which a scenario need not have): one silent for longer than stale_after_ns, or repeating exactly the same
// reading for frozen_after_ns (a live sensor's noise never does: it is stuck), is faulted: left out
// of the fusion until it reads again (a new value) and listed, with why, in the estimate.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "navigation/filters.h"

namespace devre::nav_core {

struct SensorNoise {
  double bias;
  double sigma;
};

struct NavigatorConfig {
  std::map<std::string, SensorNoise> compasses;  // id -> bias, sigma [deg]
  std::map<std::string, SensorNoise> speeds;     // id -> bias, sigma [m/s]
  std::string depth_sensor = "depth";
  SensorNoise depth{0.0, 0.05};                  // [m] of depth
  double water_density_kgm3 = 1025.0;
  double gravity_mps2 = 9.81;
  double zero_depth_pressure_bar = 1.01325;
  bool calibrated = false;                       // the zero-depth pressure is a calibration
  double heading_process_noise_deg2ps3 = 4.0;   // constant-rate filter (no yaw model)
  // With a yaw model (from the vehicle file) the heading is predicted through the vehicle's yaw
  // dynamics from the commanded propeller speeds (ModelHeadingFilter); without, a constant-rate
  // filter (HeadingFilter) smooths the compasses.
  std::optional<YawModel> yaw_model;
  double heading_model_noise_deg2ps3 = 0.5;    // model error, white yaw acceleration
  double heading_bias_noise_deg2ps5 = 0.05;    // drift of the yaw acceleration bias
  double depth_process_noise_m2ps3 = 0.05;
  std::int64_t stale_after_ns = 1'000'000'000;
  std::int64_t frozen_after_ns = 0;  // 0: a repeated reading is never a fault
};

// The variance navigation gives a quantity it does not know yet (the depth before the first
// pressure reading) [its unit squared]; readers of nav/state (the safety supervisor) tell it apart.
inline constexpr double kUnknownVariance = 1e6;

struct NavEstimate {
  double x_m, y_m, heading_deg, yaw_rate_degps, speed_mps;
  std::optional<double> depth_m;  // nullopt before the first pressure reading
  double depth_rate_mps = 0.0;
  double cov[36];                 // 6 x 6 row major: x, y, depth, heading, yaw rate, speed
  bool depth_calibrated;
  std::vector<std::string> sensors_faulted;  // "compass1: stuck (the same reading for 2.0 s)"
};

class Navigator {
 public:
  explicit Navigator(NavigatorConfig config);

  // False if `id` is not a configured sensor (the reading is ignored). Values must be valid
  // (the reader has checked them).
  bool compass(const std::string& id, std::int64_t stamp_ns, double heading_deg);
  bool speed(const std::string& id, std::int64_t stamp_ns, double speed_mps);
  bool depth(const std::string& id, std::int64_t stamp_ns, double pressure_bar);
  // The propeller speeds commanded from stamp_ns on (actuators/thrusters); used by the yaw model.
  void thrusters(std::int64_t stamp_ns, const std::vector<double>& omega_radps);
  bool model_aided_heading() const { return model_heading_.has_value(); }

  // Calibration. Each restarts the depth filter (its depths stood for another zero).
  // The pressure now becomes zero depth; false (nothing changes) before any pressure reading.
  bool zero_depth_here();
  void zero_depth_pressure(double bar);
  void reset_position(double x_m, double y_m);

  // The estimate at `now_ns`, advancing dead reckoning from the previous call; nullopt before
  // the first compass reading (the dead reckoning still advances its clock).
  std::optional<NavEstimate> estimate(std::int64_t now_ns);

  double zero_depth_pressure_bar() const { return config_.zero_depth_pressure_bar; }
  double x_m() const { return position_.x_m(); }
  double y_m() const { return position_.y_m(); }
  bool calibrated() const { return config_.calibrated; }

 private:
  struct SpeedReading {
    double value = 0.0;
    std::int64_t stamp_ns = 0;
    bool seen = false;
  };
  // The mean of the speed readings fresh at now_ns and its variance; n = 0: none fresh.
  struct FusedSpeed {
    double mps = 0.0, var = 1.0;
    int n = 0;
  };
  FusedSpeed fused_speed(std::int64_t now_ns) const;
  // One sensor's liveness: false if its reading at stamp_ns is to be left out (it is stuck).
  struct Watch {
    double last = 0.0;
    std::int64_t last_ns = 0;
    std::int64_t same_since_ns = 0;  // stamp of the first of the run of equal readings
    bool seen = false;
    bool frozen = false;
  };
  bool watch(const std::string& id, std::int64_t stamp_ns, double value);
  std::vector<std::string> faulted(std::int64_t now_ns) const;
  std::map<std::string, Watch> watch_;

  NavigatorConfig config_;
  HeadingFilter heading_;
  std::optional<ModelHeadingFilter> model_heading_;
  DepthFilter depth_;
  DeadReckoning position_;
  std::map<std::string, SpeedReading> speed_readings_;
  std::optional<double> last_pressure_bar_;
  std::optional<std::int64_t> last_now_ns_;
};

}  // namespace devre::nav_core
