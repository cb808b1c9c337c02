#include "depth_log_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <cmath>
#include <fstream>

#include "devre/image/png.h"
#include "devre/runtime/scenario.h"
#include "experiment/plot.h"
#include "sensors/sensor_models.h"

namespace devre {

void DepthLogComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "output_dir", "water_density_kgm3", "gravity_mps2", "title"});
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  const std::string scenario = config.scenario != nullptr ? config.scenario->name() : "experiment";
  output_dir_ = s.string_or("output_dir", output_dir_of(config, scenario));
  title_ = s.string_or("title", scenario + ": depth sensor readings before filtering");
  const auto water =
      sensors_core::hydrostatics_of(config.scenario != nullptr ? config.scenario->vehicle_of(config) : std::nullopt);
  density_kgm3_ = s.number_or("water_density_kgm3", water.water_density_kgm3, Range::between(900, 1100));
  gravity_mps2_ = s.number_or("gravity_mps2", water.gravity_mps2, Range::between(9.7, 9.9));
  zero_bar_ = water.atmospheric_pressure_bar;
}

void DepthLogComponent::activate(Context& ctx) {
  depth_in_ = ctx.bus().reader(topics::kDepthPressure, 1024);
  calibration_in_ = ctx.bus().reader(topics::kNavCalibration, 8);
  setpoint_in_ = ctx.bus().reader(topics::kSetpoint, 64);
  nav_in_ = ctx.bus().reader(topics::kNavState, 256);
  start_ns_ = ctx.now_ns();
  rows_.clear();
}

void DepthLogComponent::step(Context& ctx) {
  for (const auto& c : calibration_in_.take()) zero_bar_ = c.zero_depth_pressure_bar();
  for (const auto& s : setpoint_in_.take()) setpoint_m_ = s.depth_active() ? std::optional(s.depth_m()) : std::nullopt;
  for (const auto& n : nav_in_.take()) nav_m_ = n.depth_m();
  for (const auto& d : depth_in_.take()) {
    if (!std::isfinite(d.pressure_bar())) {
      ctx.reject(std::string(topics::kDepthPressure.info.name), "pressure_bar", "not finite");
      continue;
    }
    const double depth = sensors_core::depth_from_pressure_m({0.0, density_kgm3_, gravity_mps2_}, d.pressure_bar(), zero_bar_);
    rows_.push_back({ns_to_s(d.header().stamp_ns() - start_ns_), depth, setpoint_m_.value_or(NAN), nav_m_.value_or(NAN)});
  }
}

std::filesystem::path DepthLogComponent::write(const std::vector<Row>& rows) const {
  std::filesystem::create_directories(output_dir_);
  const auto csv = output_dir_ / "depth.csv";
  std::ofstream out(csv);
  out << "t_s,depth_sensor_m,setpoint_m,nav_depth_m\n";
  for (const auto& r : rows) {
    out << r.t_s << ',' << r.sensor_m << ',';
    if (std::isfinite(r.setpoint_m)) out << r.setpoint_m;
    out << ',';
    if (std::isfinite(r.nav_m)) out << r.nav_m;
    out << '\n';
  }
  plot::Series sensor{"depth sensor (raw)", cv::Scalar(200, 120, 30), {}, false, true};
  plot::Series nav{"navigation (filtered)", cv::Scalar(40, 160, 40), {}, false, false};
  plot::Series sp{"set point", cv::Scalar(30, 30, 220), {}, true, false};
  for (const auto& r : rows) {
    sensor.points.emplace_back(r.t_s, r.sensor_m);
    if (std::isfinite(r.nav_m)) nav.points.emplace_back(r.t_s, r.nav_m);
    if (std::isfinite(r.setpoint_m) && (sp.points.empty() || sp.points.back().y != r.setpoint_m)) {
      sp.points.emplace_back(r.t_s, r.setpoint_m);
    }
  }
  if (!rows.empty() && !sp.points.empty()) sp.points.emplace_back(rows.back().t_s, sp.points.back().y);
  plot::Options o;
  o.title = title_;
  o.y_label = "depth [m]";
  o.invert_y = true;
  const auto png = output_dir_ / "depth.png";
  image::write_png(png, plot::time_series({sensor, nav, sp}, o));
  return png;
}

void DepthLogComponent::shutdown() {
  try {
    const auto png = write(rows_);
    spdlog::info("depth_log: {} readings -> {} and depth.csv", rows_.size(), png.string());
  } catch (const std::exception& e) {
    spdlog::error("depth_log: cannot write {}: {}", output_dir_.string(), e.what());
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::depth_log() { return std::make_unique<DepthLogComponent>(); }

}  // namespace devre
