#pragma once
// navigation: the sensor subsystem (paper section 5.2.1). Physical sensors are grouped into the
// logical sensors the behaviours use. It never reads sim/state: the same code runs on the real
// vehicle and on the simulated one.
//
//   reads   sensors/compass, sensors/water_speed, sensors/depth, hmi/calibration,
//           actuators/thrusters (the commanded propeller speeds, for the yaw model)
//   writes  nav/state (rate_hz), nav/calibration (latched: the calibration in force)
//   params  rate_hz                 nav/state rate [Hz], default 20
//           compasses: {ID: {bias_deg, sigma_deg}}   default compass1, compass2 of Table 1
//           speed_sensors: {ID: {bias_mps, sigma_mps}} default speed1, speed2 of Table 1
//           depth: {sensor, bias_m, sigma_m, water_density_kgm3, gravity_mps2,
//                   zero_depth_pressure_bar}    default: depth, Table 1, the vehicle file's water
//           heading_model           predict the heading through the vehicle's yaw dynamics from
//                                   the commanded propeller speeds (default: true when the
//                                   scenario has a vehicle file); false: a constant-rate filter
//           heading_model_noise_deg2ps3, heading_bias_noise_deg2ps5   its tuning (0.5, 0.05)
//           heading_process_noise_deg2ps3 (constant-rate filter), depth_process_noise_m2ps3
//           stale_after_s           a sensor silent this long is dropped from the fusion, 1.0
//           frozen_after_s          a sensor repeating exactly one reading this long is stuck:
//                                   left out until it reads anew; default 0 (off: a sensor of
//                                   coarse resolution may repeat itself at rest)
// A faulted sensor (silent or stuck) is listed with why in nav/state's sensors_faulted and in
// health (FAULT: degraded, the estimate goes on with the others).
//           initial_position_m      [x, y] in {E} where dead reckoning starts [m], default [0, 0]
//                                   (where the vehicle is put in the water; hmi/calibration
//                                   CALIBRATE_RESET_POSITION moves it at run time)
// Bad samples (not finite, heading outside [0, 360), pressure <= 0, unknown sensor id) are
// rejected and counted.

#include <array>
#include <map>
#include <optional>

#include "devre/runtime/node.h"
#include "navigation/navigator.h"
#include "sensors/table1.h"

namespace devre {

class NavigationComponent final : public Component {
  DEVRE_NODE_HOOKS;
  // The state sensors: a data-triggered navigation steps on each of their samples.
  std::vector<std::string> driving_inputs() const override {
    return {std::string(topics::kCompass.info.name), std::string(topics::kWaterSpeed.info.name), std::string(topics::kDepthPressure.info.name)};
  }

 private:
  // A sensor's name as this section names it: a fleet's vehicle's sensors write its own topics
  // as alpha/compass1; the section says compass1.
  std::string local_id(const std::string& source_id) const {
    return !vehicle_prefix_.empty() && source_id.rfind(vehicle_prefix_, 0) == 0 ? source_id.substr(vehicle_prefix_.size())
                                                                                 : source_id;
  }
  std::string vehicle_prefix_;
  void publish_calibration(Context& ctx);

  nav_core::NavigatorConfig config_;
  std::optional<std::array<double, 2>> initial_position_m_;  // nullopt: (0, 0)
  std::optional<nav_core::Navigator> navigator_;
  common::Source heading_source_ = common::SOURCE_REAL, speed_source_ = common::SOURCE_REAL,
                 depth_source_ = common::SOURCE_REAL;

  Reader<sensors::Heading> compass_in_;
  Reader<sensors::WaterSpeed> speed_in_;
  Reader<sensors::Pressure> depth_in_;
  Reader<nav::Calibration> calibration_in_;
  Reader<actuators::ThrusterCommand> thrusters_in_;
  Writer<nav::NavState> state_out_;
  Writer<nav::Calibration> calibration_out_;
  std::vector<std::string> faulted_ids_;  // the sensors left out of the fusion, as last logged
};

}  // namespace devre
