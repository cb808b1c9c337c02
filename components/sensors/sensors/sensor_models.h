#pragma once
// Virtual state sensors (paper section 3.2.2): "the corresponding output of the dynamic model
// plus a Gaussian error signal with the measured mean and variance" (Table 1). No DDS here.
//
// Frames: {E} north-east-down, z = depth [m]; {G} body x forward. Angles as in sim::State.

#include <cstdint>
#include <optional>
#include <random>

#include "devre/runtime/config.h"
#include "dynamics/vehicle_params.h"

namespace devre::sensors_core {

// Gaussian error with its own deterministic stream.
class ErrorSource {
 public:
  ErrorSource(double mean, double sigma, std::uint64_t seed) : dist_(mean, sigma), rng_(seed) {}
  double sample() { return dist_(rng_); }
  double mean() const { return dist_.mean(); }
  double sigma() const { return dist_.stddev(); }

 private:
  std::normal_distribution<double> dist_;
  std::mt19937_64 rng_;
};

// Compass: heading = yaw of the vehicle plus the compass error, wrapped to [0, 360).
double compass_heading_deg(double yaw_rad, double error_deg);

// Water-speed sensor: speed through the water along body x. The sensor has a dead zone: below
// `dead_zone_mps` of true relative speed it gives no response and reads exactly 0 (no error is
// added to a reading the sensor does not make).
struct WaterSpeedInput {
  double u_G_mps;                  // body-frame surge over ground
  double roll_rad, pitch_rad, yaw_rad;
  double current_north_mps, current_east_mps, current_down_mps;  // water current in {E}
};
double relative_surge_mps(const WaterSpeedInput& in);
double water_speed_reading_mps(double true_relative_mps, double dead_zone_mps, double error_mps);

// Depth sensor: measures absolute pressure. The Table 1 error is an error in metres of depth,
// applied to the depth before conversion: p = p_atm + rho g (z + e).
struct Hydrostatics {
  double atmospheric_pressure_bar = 1.01325;
  double water_density_kgm3 = 1025.0;  // as the vehicle model's default
  double gravity_mps2 = 9.81;
};
// The water of a run: the vehicle file's (dynamics: water_density_kgm3, gravity_mps2), or the
// defaults above without one. The one place a component learns its water from.
Hydrostatics hydrostatics_of(const std::optional<ConfigNode>& vehicle_file);
// The same from the vehicle already parsed (a component that reads more of it).
Hydrostatics hydrostatics_of(const std::optional<dynamics::VehicleParams>& vehicle);
double pressure_bar(const Hydrostatics& h, double depth_m);
double depth_from_pressure_m(const Hydrostatics& h, double pressure_bar, double zero_depth_pressure_bar);

// The servo-pressurised hull's air bottle (section 3.2.2): when the outside pressure rises by
// dp > 0, air from the bottle fills the hull to match: db = dp * V_h / V_b; when it falls, the
// valves vent the hull and the bottle is untouched. Temperature constant.
class BottleModel {
 public:
  BottleModel(double hull_volume_m3, double bottle_volume_m3, double initial_bottle_bar)
      : ratio_(hull_volume_m3 / bottle_volume_m3), bottle_bar_(initial_bottle_bar) {}
  // Feeds the outside absolute pressure p_k [bar]; returns the bottle pressure b_k [bar].
  double update(double outside_bar);
  double bottle_bar() const { return bottle_bar_; }

 private:
  double ratio_;
  double bottle_bar_;
  bool has_previous_ = false;
  double previous_outside_bar_ = 0.0;
};

}  // namespace devre::sensors_core
