#include "navigation/filters.h"

#include <cmath>

namespace devre::nav_core {

double wrap_360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;
}

double wrap_180(double deg) { return wrap_360(deg + 180.0) - 180.0; }

void RateFilter::reset(double value, double value_var, double rate_var) {
  x_ << value, 0.0;
  p_ << value_var, 0.0, 0.0, rate_var;
  initialized_ = true;
}

void RateFilter::predict(double dt) {
  if (dt <= 0.0) return;
  Eigen::Matrix2d f;
  f << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d q;
  q << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  x_ = f * x_;
  p_ = f * p_ * f.transpose() + q_ * q;
}

void RateFilter::update_innovation(double innovation, double r) {
  // H = [1 0]
  const double s = p_(0, 0) + r;
  const Eigen::Vector2d k = p_.col(0) / s;
  x_ += k * innovation;
  // Joseph form keeps P symmetric positive definite.
  Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity();
  ikh(0, 0) -= k(0);
  ikh(1, 0) -= k(1);
  p_ = ikh * p_ * ikh.transpose() + r * k * k.transpose();
}

void HeadingFilter::update(std::int64_t stamp_ns, double heading_deg, double sigma_deg) {
  const double r = sigma_deg * sigma_deg;
  if (!f_.initialized()) {
    f_.reset(wrap_360(heading_deg), r, 100.0);
    stamp_ns_ = stamp_ns;
    return;
  }
  f_.predict(static_cast<double>(stamp_ns - stamp_ns_) * 1e-9);
  if (stamp_ns > stamp_ns_) stamp_ns_ = stamp_ns;
  // The innovation is the shortest way round the circle: 359 and 1 are 2 degrees apart.
  f_.update_innovation(wrap_180(heading_deg - f_.value()), r);
  f_.set_value(wrap_360(f_.value()));
}

HeadingFilter::Estimate HeadingFilter::at(std::int64_t stamp_ns) const {
  RateFilter f = f_;
  f.predict(static_cast<double>(stamp_ns - stamp_ns_) * 1e-9);
  const auto& p = f.covariance();
  return {wrap_360(f.value()), f.rate(), p(0, 0), p(1, 1), p(0, 1)};
}

void DepthFilter::update(std::int64_t stamp_ns, double depth_m, double sigma_m) {
  const double r = sigma_m * sigma_m;
  if (!f_.initialized()) {
    f_.reset(depth_m, r, 1.0);
    stamp_ns_ = stamp_ns;
    return;
  }
  f_.predict(static_cast<double>(stamp_ns - stamp_ns_) * 1e-9);
  if (stamp_ns > stamp_ns_) stamp_ns_ = stamp_ns;
  f_.update_innovation(depth_m - f_.value(), r);
}

DepthFilter::Estimate DepthFilter::at(std::int64_t stamp_ns) const {
  RateFilter f = f_;
  f.predict(static_cast<double>(stamp_ns - stamp_ns_) * 1e-9);
  return {f.value(), f.rate(), f.covariance()(0, 0)};
}

void DeadReckoning::reset(double x_m, double y_m) {
  x_m_ = x_m;
  y_m_ = y_m;
  p_.setZero();
}

void DeadReckoning::advance(double dt, double v, double v_var, double heading_deg, double heading_var_deg2) {
  if (dt <= 0.0) return;
  const double psi = heading_deg * M_PI / 180.0;
  const double c = std::cos(psi), s = std::sin(psi);
  x_m_ += v * c * dt;
  y_m_ += v * s * dt;
  // d(x, y) / d(v, psi) times dt, with psi in radians.
  Eigen::Matrix2d j;
  j << c * dt, -v * s * dt, s * dt, v * c * dt;
  const double psi_var = heading_var_deg2 * (M_PI / 180.0) * (M_PI / 180.0);
  p_ += j * Eigen::Vector2d(v_var, psi_var).asDiagonal() * j.transpose();
}

}  // namespace devre::nav_core
