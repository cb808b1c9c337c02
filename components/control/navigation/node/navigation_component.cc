#include "navigation_component.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "sensors/table1.h"
#include "state_sensor_component.h"

namespace devre {
namespace {

// Table 1 of the paper: the measured error of each physical sensor. Navigation removes the mean
// (a known bias) and weighs each sensor by its sigma.
const std::map<std::string, std::pair<double, double>> kTable1Compass{
    {"compass1", {table1::kCompass1.mean, table1::kCompass1.sigma}},
    {"compass2", {table1::kCompass2.mean, table1::kCompass2.sigma}}};
const std::pair<double, double> kTable1Speed{table1::kSpeedometer.mean, table1::kSpeedometer.sigma};

}  // namespace

void NavigationComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "compasses", "speed_sensors", "depth", "heading_process_noise_deg2ps3",
                "depth_process_noise_m2ps3", "stale_after_s"});
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  heading_q_ = s.number_or("heading_process_noise_deg2ps3", 4.0, Range::positive());
  depth_q_ = s.number_or("depth_process_noise_m2ps3", 0.05, Range::positive());
  stale_after_ns_ = s_to_ns(s.number_or("stale_after_s", 1.0, Range::positive()));
  const auto water = scenario_water(config);
  density_kgm3_ = water.water_density_kgm3;
  gravity_mps2_ = water.gravity_mps2;
  zero_depth_bar_ = water.atmospheric_pressure_bar;

  if (auto c = s.find("compasses")) {
    for (const auto& [id, node] : c->entries()) {
      node.allow_keys({"bias_deg", "sigma_deg"});
      const auto def = kTable1Compass.count(id) ? kTable1Compass.at(id) : std::pair{0.0, 3.0};
      compasses_[id] = {node.number_or("bias_deg", def.first, Range::between(-180, 180)),
                        node.number_or("sigma_deg", def.second, Range::positive())};
    }
  } else {
    for (const auto& [id, ms] : kTable1Compass) compasses_[id] = {ms.first, ms.second};
  }
  if (auto c = s.find("speed_sensors")) {
    for (const auto& [id, node] : c->entries()) {
      node.allow_keys({"bias_mps", "sigma_mps"});
      speeds_[id].noise = {node.number_or("bias_mps", kTable1Speed.first, Range::between(-1, 1)),
                           node.number_or("sigma_mps", kTable1Speed.second, Range::positive())};
    }
  } else {
    for (const char* id : {"speed1", "speed2"}) speeds_[id].noise = {kTable1Speed.first, kTable1Speed.second};
  }
  if (auto d = s.find("depth")) {
    d->allow_keys({"sensor", "bias_m", "sigma_m", "water_density_kgm3", "gravity_mps2", "zero_depth_pressure_bar"});
    depth_sensor_ = d->string_or("sensor", "depth");
    depth_noise_ = {d->number_or("bias_m", table1::kDepthSensor.mean, Range::between(-10, 10)),
                    d->number_or("sigma_m", table1::kDepthSensor.sigma, Range::positive())};
    density_kgm3_ = d->number_or("water_density_kgm3", density_kgm3_, Range::between(900, 1100));
    gravity_mps2_ = d->number_or("gravity_mps2", gravity_mps2_, Range::between(9.7, 9.9));
    if (d->has("zero_depth_pressure_bar")) {
      zero_depth_bar_ = d->number("zero_depth_pressure_bar", {0.0, 10.0, true});
      calibrated_ = true;
    }
  }
}

void NavigationComponent::activate(Context& ctx) {
  heading_.emplace(heading_q_);
  depth_.emplace(depth_q_);
  compass_in_ = ctx.bus().reader(topics::kCompass, 256);
  speed_in_ = ctx.bus().reader(topics::kWaterSpeed, 256);
  depth_in_ = ctx.bus().reader(topics::kDepthPressure, 256);
  calibration_in_ = ctx.bus().reader(topics::kCalibrationCommand, 16, &ctx.wakeup());
  state_out_ = ctx.bus().writer(topics::kNavState, ctx.identity());
  calibration_out_ = ctx.bus().writer(topics::kNavCalibration, ctx.identity());
  publish_calibration(ctx);
  last_step_ns_ = ctx.now_ns();
}

void NavigationComponent::publish_calibration(Context& ctx) {
  (void)ctx;
  nav::Calibration c;
  c.kind(nav::CALIBRATE_ZERO_DEPTH_VALUE);
  c.zero_depth_pressure_bar(zero_depth_bar_);
  c.x_m(position_.x_m());
  c.y_m(position_.y_m());
  calibration_out_.write(c);
}

void NavigationComponent::step(Context& ctx) {
  const std::string compass_topic(topics::kCompass.info.name);
  for (const auto& m : compass_in_.take()) {
    auto it = compasses_.find(m.header().source_id());
    if (it == compasses_.end()) {
      ctx.reject(compass_topic, "header.source_id", "unknown compass '" + m.header().source_id() + "'");
    } else if (!std::isfinite(m.heading_deg()) || m.heading_deg() < 0.0 || m.heading_deg() >= 360.0) {
      ctx.reject(compass_topic, "heading_deg", "outside [0, 360)");
    } else {
      heading_->update(m.header().stamp_ns(), m.heading_deg() - it->second.bias, it->second.sigma);
      heading_source_ = m.header().source();
    }
  }
  const std::string speed_topic(topics::kWaterSpeed.info.name);
  for (const auto& m : speed_in_.take()) {
    auto it = speeds_.find(m.header().source_id());
    if (it == speeds_.end()) {
      ctx.reject(speed_topic, "header.source_id", "unknown speed sensor '" + m.header().source_id() + "'");
    } else if (!std::isfinite(m.speed_mps()) || std::abs(m.speed_mps()) > 20.0) {
      ctx.reject(speed_topic, "speed_mps", "not finite or beyond 20 m/s");
    } else {
      // A reading of exactly 0 is the dead zone: no response, so no bias to remove.
      it->second.value = m.speed_mps() == 0.0 ? 0.0 : m.speed_mps() - it->second.noise.bias;
      it->second.stamp_ns = m.header().stamp_ns();
      it->second.seen = true;
      speed_source_ = m.header().source();
    }
  }
  const std::string depth_topic(topics::kDepthPressure.info.name);
  for (const auto& m : depth_in_.take()) {
    if (m.header().source_id() != depth_sensor_) {
      ctx.reject(depth_topic, "header.source_id", "not the configured depth sensor '" + depth_sensor_ + "'");
    } else if (!std::isfinite(m.pressure_bar()) || m.pressure_bar() <= 0.0 || m.pressure_bar() > 200.0) {
      ctx.reject(depth_topic, "pressure_bar", "not in (0, 200] bar");
    } else {
      last_pressure_bar_ = m.pressure_bar();
      const double depth = (m.pressure_bar() - zero_depth_bar_) * 1e5 / (density_kgm3_ * gravity_mps2_);
      depth_->update(m.header().stamp_ns(), depth - depth_noise_.bias, depth_noise_.sigma);
      depth_source_ = m.header().source();
    }
  }
  for (const auto& c : calibration_in_.take()) {
    switch (c.kind()) {
      case nav::CALIBRATE_ZERO_DEPTH_HERE:
        if (!last_pressure_bar_) {
          ctx.reject(std::string(topics::kCalibrationCommand.info.name), "kind", "no pressure reading yet");
          continue;
        }
        zero_depth_bar_ = *last_pressure_bar_;
        break;
      case nav::CALIBRATE_ZERO_DEPTH_VALUE:
        if (!std::isfinite(c.zero_depth_pressure_bar()) || c.zero_depth_pressure_bar() <= 0.0) {
          ctx.reject(std::string(topics::kCalibrationCommand.info.name), "zero_depth_pressure_bar", "must be > 0");
          continue;
        }
        zero_depth_bar_ = c.zero_depth_pressure_bar();
        break;
      case nav::CALIBRATE_RESET_POSITION:
        if (!std::isfinite(c.x_m()) || !std::isfinite(c.y_m())) {
          ctx.reject(std::string(topics::kCalibrationCommand.info.name), "x_m/y_m", "not finite");
          continue;
        }
        position_.reset(c.x_m(), c.y_m());
        break;
    }
    calibrated_ = true;
    depth_.emplace(depth_q_);  // the old depths stood for another zero
    spdlog::info("{}: calibration: zero depth at {:.5f} bar, position ({:.2f}, {:.2f}) m", ctx.name(), zero_depth_bar_,
                 position_.x_m(), position_.y_m());
    publish_calibration(ctx);
  }

  const std::int64_t now = ctx.now_ns();
  const double dt = ns_to_s(now - last_step_ns_);
  last_step_ns_ = now;
  if (!heading_->initialized()) return;  // nothing to say before the first compass reading
  const auto h = heading_->at(now);

  double speed_sum = 0.0, speed_var_sum = 0.0;
  int n = 0;
  for (const auto& [id, sp] : speeds_) {
    if (!sp.seen || now - sp.stamp_ns > stale_after_ns_) continue;
    speed_sum += sp.value;
    speed_var_sum += sp.noise.sigma * sp.noise.sigma;
    ++n;
  }
  const double speed = n > 0 ? speed_sum / n : 0.0;
  const double speed_var = n > 0 ? speed_var_sum / (n * n) : 1.0;
  if (n > 0) position_.advance(dt, speed, speed_var, h.heading_deg, h.heading_var_deg2);

  nav::NavState out;
  out.x_m(position_.x_m());
  out.y_m(position_.y_m());
  out.heading_deg(h.heading_deg);
  out.yaw_rate_degps(h.yaw_rate_degps);
  out.speed_mps(speed);
  auto& cov = out.covariance();
  cov.fill(0.0);
  cov[0 * 6 + 0] = position_.covariance()(0, 0);
  cov[0 * 6 + 1] = cov[1 * 6 + 0] = position_.covariance()(0, 1);
  cov[1 * 6 + 1] = position_.covariance()(1, 1);
  cov[3 * 6 + 3] = h.heading_var_deg2;
  cov[3 * 6 + 4] = cov[4 * 6 + 3] = h.cov_heading_rate;
  cov[4 * 6 + 4] = h.yaw_rate_var;
  cov[5 * 6 + 5] = speed_var;
  if (depth_->initialized()) {
    const auto d = depth_->at(now);
    out.depth_m(d.depth_m);
    out.depth_rate_mps(d.rate_mps);
    cov[2 * 6 + 2] = d.depth_var_m2;
  } else {
    out.depth_m(0.0);
    cov[2 * 6 + 2] = 1e6;  // unknown
  }
  out.depth_calibrated(calibrated_);
  // The estimate is as virtual as the sensors it fuses.
  state_out_.set_source(derived_source({heading_source_, speed_source_, depth_source_}));
  state_out_.write_stamped(out, now);
}

void NavigationComponent::shutdown() {
  compass_in_.reset();
  speed_in_.reset();
  depth_in_.reset();
  calibration_in_.reset();
  state_out_.reset();
  calibration_out_.reset();
}

}  // namespace devre
