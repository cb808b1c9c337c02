#include "navigation/navigator.h"

#include <algorithm>
#include <cstdio>

#include "sensors/sensor_models.h"

namespace devre::nav_core {

Navigator::Navigator(NavigatorConfig config)
    : config_(std::move(config)),
      heading_(config_.heading_process_noise_deg2ps3),
      depth_(config_.depth_process_noise_m2ps3) {
  if (config_.yaw_model) {
    model_heading_.emplace(*config_.yaw_model, config_.heading_model_noise_deg2ps3, config_.heading_bias_noise_deg2ps5);
  }
}

bool Navigator::compass(const std::string& id, std::int64_t stamp_ns, double heading_deg) {
  const auto it = config_.compasses.find(id);
  if (it == config_.compasses.end()) return false;
  if (!watch(id, stamp_ns, heading_deg)) return true;  // stuck: known, left out
  if (model_heading_) {
    model_heading_->update(stamp_ns, heading_deg - it->second.bias, it->second.sigma);
  } else {
    heading_.update(stamp_ns, heading_deg - it->second.bias, it->second.sigma);
  }
  return true;
}

void Navigator::thrusters(std::int64_t stamp_ns, const std::vector<double>& omega_radps) {
  if (model_heading_) model_heading_->command(stamp_ns, omega_radps);
}

bool Navigator::speed(const std::string& id, std::int64_t stamp_ns, double speed_mps) {
  const auto it = config_.speeds.find(id);
  if (it == config_.speeds.end()) return false;
  // A reading of exactly 0 is the dead zone, which a live sensor repeats: no sign of a stuck one.
  if (speed_mps == 0.0) watch_[id] = Watch{0.0, stamp_ns, stamp_ns, true, false};
  else if (!watch(id, stamp_ns, speed_mps)) return true;  // stuck: left out, goes stale
  auto& r = speed_readings_[id];
  // A reading of exactly 0 is the dead zone: no response, so no bias to remove.
  r.value = speed_mps == 0.0 ? 0.0 : speed_mps - it->second.bias;
  r.stamp_ns = stamp_ns;
  r.seen = true;
  // The yaw model's lift term needs the speed through the water (this reading is fresh).
  if (model_heading_) model_heading_->speed(fused_speed(stamp_ns).mps);
  return true;
}

Navigator::FusedSpeed Navigator::fused_speed(std::int64_t now_ns) const {
  FusedSpeed f;
  double sum = 0.0, var_sum = 0.0;
  for (const auto& [id, r] : speed_readings_) {
    if (!r.seen || now_ns - r.stamp_ns > config_.stale_after_ns) continue;
    const double sigma = config_.speeds.at(id).sigma;
    sum += r.value;
    var_sum += sigma * sigma;
    ++f.n;
  }
  if (f.n > 0) {
    f.mps = sum / f.n;
    f.var = var_sum / (f.n * f.n);
  }
  return f;
}

bool Navigator::depth(const std::string& id, std::int64_t stamp_ns, double pressure_bar) {
  if (id != config_.depth_sensor) return false;
  if (!watch(id, stamp_ns, pressure_bar)) return true;  // stuck: left out
  last_pressure_bar_ = pressure_bar;
  const double d = sensors_core::depth_from_pressure_m({0.0, config_.water_density_kgm3, config_.gravity_mps2},
                                                      pressure_bar, config_.zero_depth_pressure_bar);
  depth_.update(stamp_ns, d - config_.depth.bias, config_.depth.sigma);
  return true;
}

bool Navigator::watch(const std::string& id, std::int64_t stamp_ns, double value) {
  Watch& w = watch_[id];
  if (!w.seen || value != w.last) {
    w.same_since_ns = stamp_ns;
    w.frozen = false;
  }
  w.last = value;
  w.last_ns = stamp_ns;
  w.seen = true;
  if (config_.frozen_after_ns > 0 && stamp_ns - w.same_since_ns >= config_.frozen_after_ns) w.frozen = true;
  return !w.frozen;
}

std::vector<std::string> Navigator::faulted(std::int64_t now_ns) const {
  std::vector<std::string> out;
  char line[160];
  for (const auto& [id, w] : watch_) {
    if (w.frozen) {
      std::snprintf(line, sizeof line, "%s: stuck (the same reading for %.1f s)", id.c_str(),
                    static_cast<double>(w.last_ns - w.same_since_ns) / 1e9);
      out.emplace_back(line);
    } else if (now_ns - w.last_ns > config_.stale_after_ns) {
      std::snprintf(line, sizeof line, "%s: silent for %.1f s", id.c_str(), static_cast<double>(now_ns - w.last_ns) / 1e9);
      out.emplace_back(line);
    }
  }
  return out;
}

bool Navigator::zero_depth_here() {
  if (!last_pressure_bar_) return false;
  zero_depth_pressure(*last_pressure_bar_);
  return true;
}

void Navigator::zero_depth_pressure(double bar) {
  config_.zero_depth_pressure_bar = bar;
  config_.calibrated = true;
  depth_ = DepthFilter(config_.depth_process_noise_m2ps3);
}

void Navigator::reset_position(double x_m, double y_m) {
  position_.reset(x_m, y_m);
  config_.calibrated = true;
  depth_ = DepthFilter(config_.depth_process_noise_m2ps3);
}

std::optional<NavEstimate> Navigator::estimate(std::int64_t now_ns) {
  const double dt = last_now_ns_ ? static_cast<double>(now_ns - *last_now_ns_) / 1e9 : 0.0;
  last_now_ns_ = now_ns;
  if (model_heading_ ? !model_heading_->initialized() : !heading_.initialized()) return std::nullopt;
  const auto h = model_heading_ ? model_heading_->at(now_ns) : heading_.at(now_ns);

  const FusedSpeed s = fused_speed(now_ns);
  const double speed = s.mps, speed_var = s.var;
  if (s.n > 0) position_.advance(dt, speed, speed_var, h.heading_deg, h.heading_var_deg2);

  NavEstimate e{};
  e.x_m = position_.x_m();
  e.y_m = position_.y_m();
  e.heading_deg = h.heading_deg;
  e.yaw_rate_degps = h.yaw_rate_degps;
  e.speed_mps = speed;
  std::fill(std::begin(e.cov), std::end(e.cov), 0.0);
  e.cov[0 * 6 + 0] = position_.covariance()(0, 0);
  e.cov[0 * 6 + 1] = e.cov[1 * 6 + 0] = position_.covariance()(0, 1);
  e.cov[1 * 6 + 1] = position_.covariance()(1, 1);
  e.cov[3 * 6 + 3] = h.heading_var_deg2;
  e.cov[3 * 6 + 4] = e.cov[4 * 6 + 3] = h.cov_heading_rate;
  e.cov[4 * 6 + 4] = h.yaw_rate_var;
  e.cov[5 * 6 + 5] = speed_var;
  if (depth_.initialized()) {
    const auto d = depth_.at(now_ns);
    e.depth_m = d.depth_m;
    e.depth_rate_mps = d.rate_mps;
    e.cov[2 * 6 + 2] = d.depth_var_m2;
  } else {
    e.cov[2 * 6 + 2] = kUnknownVariance;
  }
  e.depth_calibrated = config_.calibrated;
  e.sensors_faulted = faulted(now_ns);
  return e;
}

}  // namespace devre::nav_core
