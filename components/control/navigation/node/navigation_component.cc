#include "navigation_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_model.h"
#include "sensors/sensor_models.h"
#include "sensors/table1.h"

namespace devre {
namespace {

// Table 1 of the paper: the measured error of each physical sensor. Navigation removes the mean
// (a known bias) and weighs each sensor by its sigma.
const std::map<std::string, std::pair<double, double>> kTable1Compass{
    {"compass1", {table1::kCompass1.mean, table1::kCompass1.sigma}},
    {"compass2", {table1::kCompass2.mean, table1::kCompass2.sigma}}};
const std::pair<double, double> kTable1Speed{table1::kSpeedometer.mean, table1::kSpeedometer.sigma};

// The yaw row of the vehicle model: inertia with added inertia, yaw damping, each propeller's
// yaw moment per omega |omega| (its gain times its lever, B(5, i)).
nav_core::YawModel yaw_model_of(const dynamics::VehicleParams& p) {
  const dynamics::VehicleModel model(p);
  nav_core::YawModel y;
  y.inertia_kgm2 = model.mass_matrix()(5, 5);
  y.damping_linear_nms = p.damping_linear(5);
  y.damping_lift_kgm = p.damping_lift(5);
  y.damping_quadratic_nms2 = p.damping_quadratic(5);
  y.sway_mass_kg = model.mass_matrix()(1, 1);
  y.surge_mass_kg = model.mass_matrix()(0, 0);
  y.munk_kg = p.added_mass(1) - p.added_mass(0);
  y.sway_linear_nspm = p.damping_linear(1);
  y.sway_lift_kgpm = p.damping_lift(1);
  y.sway_quadratic_kgpm = p.damping_quadratic(1);
  for (int i = 0; i < model.thruster_count(); ++i) {
    const auto& t = p.thrusters[static_cast<std::size_t>(i)];
    y.propellers.push_back({model.thruster_matrix()(5, i) * t.gain_n_per_radps2, t.max_omega_radps, t.max_slew_radps2});
  }
  return y;
}

}  // namespace

void NavigationComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "compasses", "speed_sensors", "depth", "heading_process_noise_deg2ps3",
                "heading_model", "heading_model_noise_deg2ps3", "heading_bias_noise_deg2ps5",
                "depth_process_noise_m2ps3", "stale_after_s", "frozen_after_s", "initial_position_m"});
  nav_core::NavigatorConfig& c = config_;
  c = nav_core::NavigatorConfig{};
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  c.heading_process_noise_deg2ps3 = s.number_or("heading_process_noise_deg2ps3", 4.0, Range::positive());
  const bool has_vehicle = config.scenario != nullptr && config.scenario->vehicle_of(config).has_value();
  if (s.boolean_or("heading_model", has_vehicle)) {
    c.yaw_model = yaw_model_of(dynamics::load_vehicle(config.scenario->require_vehicle(config)));
  }
  c.heading_model_noise_deg2ps3 = s.number_or("heading_model_noise_deg2ps3", c.heading_model_noise_deg2ps3, Range::positive());
  c.heading_bias_noise_deg2ps5 = s.number_or("heading_bias_noise_deg2ps5", c.heading_bias_noise_deg2ps5, Range::positive());
  c.depth_process_noise_m2ps3 = s.number_or("depth_process_noise_m2ps3", 0.05, Range::positive());
  c.stale_after_ns = s_to_ns(s.number_or("stale_after_s", 1.0, Range::positive()));
  c.frozen_after_ns = s_to_ns(s.number_or("frozen_after_s", 0.0, Range::at_least(0.0)));
  const auto water =
      sensors_core::hydrostatics_of(config.scenario != nullptr ? config.scenario->vehicle_of(config) : std::nullopt);
  c.water_density_kgm3 = water.water_density_kgm3;
  c.gravity_mps2 = water.gravity_mps2;
  c.zero_depth_pressure_bar = water.atmospheric_pressure_bar;
  c.depth = {table1::kDepthSensor.mean, table1::kDepthSensor.sigma};

  if (auto n = s.find("compasses")) {
    for (const auto& [id, node] : n->entries()) {
      node.allow_keys({"bias_deg", "sigma_deg"});
      const auto def = kTable1Compass.count(id) ? kTable1Compass.at(id) : std::pair{0.0, 3.0};
      c.compasses[id] = {node.number_or("bias_deg", def.first, Range::between(-180, 180)),
                         node.number_or("sigma_deg", def.second, Range::positive())};
    }
  } else {
    for (const auto& [id, ms] : kTable1Compass) c.compasses[id] = {ms.first, ms.second};
  }
  if (auto n = s.find("speed_sensors")) {
    for (const auto& [id, node] : n->entries()) {
      node.allow_keys({"bias_mps", "sigma_mps"});
      c.speeds[id] = {node.number_or("bias_mps", kTable1Speed.first, Range::between(-1, 1)),
                      node.number_or("sigma_mps", kTable1Speed.second, Range::positive())};
    }
  } else {
    for (const char* id : {"speed1", "speed2"}) c.speeds[id] = {kTable1Speed.first, kTable1Speed.second};
  }
  if (auto d = s.find("depth")) {
    d->allow_keys({"sensor", "bias_m", "sigma_m", "water_density_kgm3", "gravity_mps2", "zero_depth_pressure_bar"});
    c.depth_sensor = d->string_or("sensor", "depth");
    c.depth = {d->number_or("bias_m", table1::kDepthSensor.mean, Range::between(-10, 10)),
               d->number_or("sigma_m", table1::kDepthSensor.sigma, Range::positive())};
    c.water_density_kgm3 = d->number_or("water_density_kgm3", c.water_density_kgm3, Range::between(900, 1100));
    c.gravity_mps2 = d->number_or("gravity_mps2", c.gravity_mps2, Range::between(9.7, 9.9));
    if (d->has("zero_depth_pressure_bar")) {
      c.zero_depth_pressure_bar = d->number("zero_depth_pressure_bar", {0.0, 10.0, true});
      c.calibrated = true;
    }
  }
  vehicle_prefix_ = config.vehicle.empty() ? "" : config.vehicle + "/";
  initial_position_m_.reset();
  if (s.has("initial_position_m")) {
    const auto p = s.numbers("initial_position_m", 2, Range::between(-1e7, 1e7));
    initial_position_m_ = std::array<double, 2>{p[0], p[1]};
  } else if (const VehicleSpec* v = config.scenario != nullptr ? config.scenario->spec_of(config) : nullptr;
             v != nullptr && v->start_position_m) {
    initial_position_m_ = std::array<double, 2>{(*v->start_position_m)[0], (*v->start_position_m)[1]};  // its start
  }
}

void NavigationComponent::activate(Context& ctx) {
  navigator_.emplace(config_);
  if (initial_position_m_) navigator_->reset_position((*initial_position_m_)[0], (*initial_position_m_)[1]);
  compass_in_ = ctx.bus().reader(topics::kCompass, 256);
  speed_in_ = ctx.bus().reader(topics::kWaterSpeed, 256);
  depth_in_ = ctx.bus().reader(topics::kDepthPressure, 256);
  if (config_.yaw_model) thrusters_in_ = ctx.bus().reader(topics::kThrusterCommand, 256);
  calibration_in_ = ctx.bus().reader(topics::kCalibrationCommand, 16, &ctx.wakeup());
  state_out_ = ctx.bus().writer(topics::kNavState, ctx.identity());
  calibration_out_ = ctx.bus().writer(topics::kNavCalibration, ctx.identity());
  publish_calibration(ctx);
  navigator_->estimate(ctx.now_ns());  // starts dead reckoning's clock
}

void NavigationComponent::publish_calibration(Context& ctx) {
  (void)ctx;
  nav::Calibration c;
  c.kind(nav::CALIBRATE_ZERO_DEPTH_VALUE);
  c.zero_depth_pressure_bar(navigator_->zero_depth_pressure_bar());
  c.x_m(navigator_->x_m());
  c.y_m(navigator_->y_m());
  calibration_out_.write(c);
}

namespace {

// Gives each sample of one sensor topic to the navigator (accept: false when it does not know
// the sender, which is then rejected and counted as why(sample) says); `source` follows the last
// accepted sample's.
template <typename T, typename Accept, typename Why>
void feed(Context& ctx, Reader<T>& in, common::Source& source, Accept&& accept, Why&& why) {
  for (const auto& m : in.take()) {
    if (accept(m)) source = m.header().source();
    else ctx.reject(in.topic(), "header.source_id", why(m));
  }
}

}  // namespace

void NavigationComponent::step(Context& ctx) {
  // The readers have validated every value; what is left to check is who sent it.
  // Commands first: a compass reading is predicted through the commands stamped before it.
  if (config_.yaw_model) {
    for (const auto& m : thrusters_in_.take()) {
      navigator_->thrusters(m.header().stamp_ns(), std::vector<double>(m.omega_radps().begin(), m.omega_radps().end()));
    }
  }
  feed(ctx, compass_in_, heading_source_,
       [&](const auto& m) { return navigator_->compass(local_id(m.header().source_id()), m.header().stamp_ns(), m.heading_deg()); },
       [](const auto& m) { return "unknown compass '" + m.header().source_id() + "'"; });
  feed(ctx, speed_in_, speed_source_,
       [&](const auto& m) { return navigator_->speed(local_id(m.header().source_id()), m.header().stamp_ns(), m.speed_mps()); },
       [](const auto& m) { return "unknown speed sensor '" + m.header().source_id() + "'"; });
  feed(ctx, depth_in_, depth_source_,
       [&](const auto& m) { return navigator_->depth(local_id(m.header().source_id()), m.header().stamp_ns(), m.pressure_bar()); },
       [&](const auto&) { return "not the configured depth sensor '" + config_.depth_sensor + "'"; });
  for (const auto& c : calibration_in_.take()) {
    switch (c.kind()) {
      case nav::CALIBRATE_ZERO_DEPTH_HERE:
        if (!navigator_->zero_depth_here()) {
          ctx.reject(std::string(topics::kCalibrationCommand.info.name), "kind", "no pressure reading yet");
          continue;
        }
        break;
      case nav::CALIBRATE_ZERO_DEPTH_VALUE: navigator_->zero_depth_pressure(c.zero_depth_pressure_bar()); break;
      case nav::CALIBRATE_RESET_POSITION: navigator_->reset_position(c.x_m(), c.y_m()); break;
    }
    spdlog::info("{}: calibration: zero depth at {:.5f} bar, position ({:.2f}, {:.2f}) m", ctx.name(),
                 navigator_->zero_depth_pressure_bar(), navigator_->x_m(), navigator_->y_m());
    publish_calibration(ctx);
  }

  const std::int64_t now = ctx.now_ns();
  const auto e = navigator_->estimate(now);
  if (!e) return;  // nothing to say before the first compass reading
  nav::NavState out;
  out.x_m(e->x_m);
  out.y_m(e->y_m);
  out.heading_deg(e->heading_deg);
  out.yaw_rate_degps(e->yaw_rate_degps);
  out.speed_mps(e->speed_mps);
  std::copy(std::begin(e->cov), std::end(e->cov), out.covariance().begin());
  out.depth_m(e->depth_m.value_or(0.0));
  out.depth_rate_mps(e->depth_rate_mps);
  out.depth_calibrated(e->depth_calibrated);
  out.sensors_faulted(e->sensors_faulted);
  std::vector<std::string> ids;
  for (const auto& f : e->sensors_faulted) ids.push_back(f.substr(0, f.find(':')));
  if (ids != faulted_ids_) {
    for (const auto& f : e->sensors_faulted) {
      if (std::find(faulted_ids_.begin(), faulted_ids_.end(), f.substr(0, f.find(':'))) == faulted_ids_.end()) {
        spdlog::warn("{}: {}: left out of the fusion", ctx.name(), f);
      }
    }
    for (const auto& id : faulted_ids_) {
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) spdlog::info("{}: {} back in the fusion", ctx.name(), id);
    }
    faulted_ids_ = ids;
  }
  // Degraded, not stopped: the estimate goes on without the faulted sensors (health says which).
  ctx.health().set_fault(!e->sensors_faulted.empty(), join(e->sensors_faulted, "; "));
  // The estimate is as virtual as the sensors it fuses.
  state_out_.set_source(derived_source({heading_source_, speed_source_, depth_source_}));
  state_out_.write_stamped(out, now);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::navigation() { return std::make_unique<NavigationComponent>(); }

}  // namespace devre
