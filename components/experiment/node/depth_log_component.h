#pragma once
// depth_log: records a depth experiment and leaves its figure (the paper's Fig. 7a/7b: the depth
// sensor's readings before filtering, with the set points, against time).
//
//   reads   sensors/depth (raw pressure), nav/calibration (zero-depth pressure in force),
//           control/setpoint, nav/state (the filtered depth, drawn for comparison)
//   writes  at shutdown, in output_dir: depth.csv (one row per depth reading:
//           t_s, depth_sensor_m, setpoint_m, nav_depth_m) and depth.png
//   params  rate_hz             [Hz], default 20
//           output_dir          default out/<scenario name>, relative to the working directory
//           water_density_kgm3, gravity_mps2  to turn pressure into depth (as navigation does)
//           title               of the figure

#include <filesystem>
#include <optional>

#include "devre/runtime/node.h"

namespace devre {

class DepthLogComponent final : public Component {
  DEVRE_NODE_HOOKS;
  struct Row {
    double t_s, sensor_m, setpoint_m, nav_m;
  };
  void shutdown() override;

  // Writes depth.csv and depth.png; returns the PNG's path.
  std::filesystem::path write(const std::vector<Row>& rows) const;

 private:
  std::filesystem::path output_dir_;
  std::string title_;
  double density_kgm3_ = 0.0, gravity_mps2_ = 0.0;  // the scenario's water (sensors_core::hydrostatics_of)
  double zero_bar_ = 0.0;
  std::optional<double> setpoint_m_, nav_m_;
  std::int64_t start_ns_ = 0;
  std::vector<Row> rows_;
  Reader<sensors::Pressure> depth_in_;
  Reader<nav::Calibration> calibration_in_;
  Reader<control::Setpoint> setpoint_in_;
  Reader<nav::NavState> nav_in_;
};

}  // namespace devre
