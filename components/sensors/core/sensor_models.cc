#include "sensors/sensor_models.h"

#include <algorithm>
#include <cmath>

#include "devre/units.h"
#include "dynamics/vehicle_params.h"

namespace devre::sensors_core {

double compass_heading_deg(double yaw_rad, double error_deg) {
  return wrap_360_deg(rad_to_deg(yaw_rad) + error_deg);
}

double relative_surge_mps(const WaterSpeedInput& in) {
  // x row of R^T (the earth-to-body rotation, ZYX Euler) applied to the current.
  // Roll does not enter: it turns about the body x axis itself.
  const double cth = std::cos(in.pitch_rad), sth = std::sin(in.pitch_rad);
  const double cpsi = std::cos(in.yaw_rad), spsi = std::sin(in.yaw_rad);
  const double current_x_G = cpsi * cth * in.current_north_mps + spsi * cth * in.current_east_mps - sth * in.current_down_mps;
  return in.u_G_mps - current_x_G;
}

double water_speed_reading_mps(double true_relative_mps, double dead_zone_mps, double error_mps) {
  if (std::abs(true_relative_mps) < dead_zone_mps) return 0.0;
  return true_relative_mps + error_mps;
}

Hydrostatics hydrostatics_of(const std::optional<dynamics::VehicleParams>& vehicle) {
  Hydrostatics h;
  if (vehicle) {
    h.water_density_kgm3 = vehicle->water_density_kgm3;
    h.gravity_mps2 = vehicle->gravity_mps2;
  }
  return h;
}

Hydrostatics hydrostatics_of(const std::optional<ConfigNode>& vehicle_file) {
  if (!vehicle_file) return hydrostatics_of(std::optional<dynamics::VehicleParams>{});
  return hydrostatics_of(std::optional<dynamics::VehicleParams>(dynamics::load_vehicle(*vehicle_file)));
}

double pressure_bar(const Hydrostatics& h, double depth_m) {
  const double depth = std::max(depth_m, 0.0);  // above the surface the sensor reads the air
  return h.atmospheric_pressure_bar + h.water_density_kgm3 * h.gravity_mps2 * depth / 1e5;
}

double depth_from_pressure_m(const Hydrostatics& h, double pressure, double zero_depth_pressure_bar) {
  return (pressure - zero_depth_pressure_bar) * 1e5 / (h.water_density_kgm3 * h.gravity_mps2);
}

double BottleModel::update(double outside_bar) {
  if (has_previous_) {
    const double dp = outside_bar - previous_outside_bar_;
    if (dp > 0.0) bottle_bar_ -= dp * ratio_;
  }
  has_previous_ = true;
  previous_outside_bar_ = outside_bar;
  return bottle_bar_;
}

}  // namespace devre::sensors_core
