#include "navigation/filters.h"

#include <algorithm>
#include <cmath>

#include "devre/units.h"

namespace devre::nav_core {

void RateFilter::reset(std::int64_t stamp_ns, double value, double value_var, double rate_var) {
  x_ << value, 0.0;
  p_ << value_var, 0.0, 0.0, rate_var;
  initialized_ = true;
  stamp_ns_ = stamp_ns;
}

void RateFilter::predict_to(std::int64_t stamp_ns) {
  predict(static_cast<double>(stamp_ns - stamp_ns_) * 1e-9);
  if (stamp_ns > stamp_ns_) stamp_ns_ = stamp_ns;
}

RateFilter RateFilter::at(std::int64_t stamp_ns) const {
  RateFilter f = *this;
  f.predict_to(stamp_ns);
  return f;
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
  if (!f_.initialized()) return f_.reset(stamp_ns, wrap_360_deg(heading_deg), r, 100.0);
  f_.predict_to(stamp_ns);
  // The innovation is the shortest way round the circle: 359 and 1 are 2 degrees apart.
  f_.update_innovation(wrap_180_deg(heading_deg - f_.value()), r);
  f_.set_value(wrap_360_deg(f_.value()));
}

HeadingFilter::Estimate HeadingFilter::at(std::int64_t stamp_ns) const {
  const RateFilter f = f_.at(stamp_ns);
  const auto& p = f.covariance();
  return {wrap_360_deg(f.value()), f.rate(), p(0, 0), p(1, 1), p(0, 1)};
}

namespace {
constexpr double kMaxSubstepS = 0.01;     // integration step of the yaw model
constexpr std::size_t kMaxPending = 256;  // commands ahead of the filter's time
}  // namespace

ModelHeadingFilter::ModelHeadingFilter(YawModel model, double rate_noise_deg2ps3, double bias_noise_deg2ps5)
    : model_(std::move(model)),
      q_rate_(deg_to_rad(deg_to_rad(rate_noise_deg2ps3))),
      q_bias_(deg_to_rad(deg_to_rad(bias_noise_deg2ps5))),
      omega_(model_.propellers.size(), 0.0),
      target_(model_.propellers.size(), 0.0) {}

void ModelHeadingFilter::command(std::int64_t stamp_ns, const std::vector<double>& omega_radps) {
  Command c{stamp_ns, std::vector<double>(model_.propellers.size(), 0.0)};
  for (std::size_t i = 0; i < c.omega_radps.size() && i < omega_radps.size(); ++i) {
    const double limit = model_.propellers[i].max_omega_radps;
    c.omega_radps[i] = std::clamp(omega_radps[i], -limit, limit);
  }
  if (!initialized_ || stamp_ns <= stamp_ns_) {  // in force now (a late one: as of now)
    target_ = std::move(c.omega_radps);
    return;
  }
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), stamp_ns,
                                   [](std::int64_t t, const Command& x) { return t < x.stamp_ns; });
  pending_.insert(at, std::move(c));
  if (pending_.size() > kMaxPending) {  // nobody updates: apply the oldest
    target_ = std::move(pending_.front().omega_radps);
    pending_.erase(pending_.begin());
  }
}

void ModelHeadingFilter::integrate(double dt) {
  double moment = 0.0;
  for (std::size_t i = 0; i < omega_.size(); ++i) {
    const auto& pr = model_.propellers[i];
    const double change = pr.max_slew_radps2 * dt;
    omega_[i] += std::clamp(target_[i] - omega_[i], -change, change);
    moment += pr.moment_nm_per_radps2 * omega_[i] * std::abs(omega_[i]);
  }
  const double r = x_(1), v = sway_mps_, u = surge_mps_;
  const double speed = std::abs(u);
  const double damping = model_.damping_linear_nms + model_.damping_lift_kgm * speed;
  // Yaw and sway accelerations at (r, v); integrated by Heun's method (second order).
  auto rates = [&](double rr, double vv, double* r_dot, double* v_dot) {
    *r_dot = (moment - (damping + model_.damping_quadratic_nms2 * std::abs(rr)) * rr - model_.munk_kg * u * vv) /
                 model_.inertia_kgm2 +
             x_(2);
    const double sway_damping =
        model_.sway_linear_nspm + model_.sway_lift_kgpm * speed + model_.sway_quadratic_kgpm * std::abs(vv);
    *v_dot = (-sway_damping * vv - model_.surge_mass_kg * u * rr) / model_.sway_mass_kg;
  };
  double r1, v1, r2, v2;
  rates(r, v, &r1, &v1);
  rates(r + r1 * dt, v + v1 * dt, &r2, &v2);
  const double r_next = r + 0.5 * (r1 + r2) * dt;
  sway_mps_ = v + 0.5 * (v1 + v2) * dt;
  x_(0) += 0.5 * (r + r_next) * dt;
  x_(1) = r_next;
  // Linearised about the current rate: d(accel)/dr = -(damping + 2 N_rr |r|) / I.
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  const double a_r = -(damping + 2.0 * model_.damping_quadratic_nms2 * std::abs(r)) / model_.inertia_kgm2;
  f(0, 1) = dt + 0.5 * a_r * dt * dt;
  f(0, 2) = 0.5 * dt * dt;
  f(1, 1) = 1.0 + a_r * dt;
  f(1, 2) = dt;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = q_rate_ * dt * dt * dt / 3.0;
  q(0, 1) = q(1, 0) = q_rate_ * dt * dt / 2.0;
  q(1, 1) = q_rate_ * dt;
  q(2, 2) = q_bias_ * dt;
  p_ = f * p_ * f.transpose() + q;
}

void ModelHeadingFilter::propagate(std::int64_t to_ns) {
  while (stamp_ns_ < to_ns) {
    std::int64_t next = to_ns;
    if (!pending_.empty() && pending_.front().stamp_ns < next) next = pending_.front().stamp_ns;
    double left = static_cast<double>(next - stamp_ns_) * 1e-9;
    while (left > 0.0) {
      const double h = std::min(left, kMaxSubstepS);
      integrate(h);
      left -= h;
    }
    stamp_ns_ = next;
    while (!pending_.empty() && pending_.front().stamp_ns <= stamp_ns_) {
      target_ = std::move(pending_.front().omega_radps);
      pending_.erase(pending_.begin());
    }
  }
}

void ModelHeadingFilter::update(std::int64_t stamp_ns, double heading_deg, double sigma_deg) {
  const double r = deg_to_rad(sigma_deg) * deg_to_rad(sigma_deg);
  if (!initialized_) {
    x_ << deg_to_rad(wrap_360_deg(heading_deg)), 0.0, 0.0;
    p_ = Eigen::Vector3d(r, 0.01, 1e-4).asDiagonal();
    stamp_ns_ = stamp_ns;
    initialized_ = true;
    return;
  }
  propagate(stamp_ns);  // a reading older than the filter is used as of now
  const double innovation = deg_to_rad(wrap_180_deg(heading_deg - rad_to_deg(x_(0))));
  const double s = p_(0, 0) + r;
  const Eigen::Vector3d k = p_.col(0) / s;
  x_ += k * innovation;
  Eigen::Matrix3d ikh = Eigen::Matrix3d::Identity();
  ikh.col(0) -= k;
  p_ = ikh * p_ * ikh.transpose() + r * k * k.transpose();  // Joseph form
  x_(0) = deg_to_rad(wrap_360_deg(rad_to_deg(x_(0))));
}

ModelHeadingFilter::Estimate ModelHeadingFilter::at(std::int64_t stamp_ns) const {
  ModelHeadingFilter f = *this;
  f.propagate(stamp_ns);
  const auto deg2 = [](double rad2) { return rad_to_deg(rad_to_deg(rad2)); };
  return {wrap_360_deg(rad_to_deg(f.x_(0))), rad_to_deg(f.x_(1)), deg2(f.p_(0, 0)), deg2(f.p_(1, 1)), deg2(f.p_(0, 1))};
}

double ModelHeadingFilter::bias_degps2() const { return rad_to_deg(x_(2)); }

void DepthFilter::update(std::int64_t stamp_ns, double depth_m, double sigma_m) {
  const double r = sigma_m * sigma_m;
  if (!f_.initialized()) return f_.reset(stamp_ns, depth_m, r, 1.0);
  f_.predict_to(stamp_ns);
  f_.update_innovation(depth_m - f_.value(), r);
}

DepthFilter::Estimate DepthFilter::at(std::int64_t stamp_ns) const {
  const RateFilter f = f_.at(stamp_ns);
  return {f.value(), f.rate(), f.covariance()(0, 0)};
}

void DeadReckoning::reset(double x_m, double y_m) {
  x_m_ = x_m;
  y_m_ = y_m;
  p_.setZero();
}

void DeadReckoning::advance(double dt, double v, double v_var, double heading_deg, double heading_var_deg2) {
  if (dt <= 0.0) return;
  const double psi = deg_to_rad(heading_deg);
  const double c = std::cos(psi), s = std::sin(psi);
  x_m_ += v * c * dt;
  y_m_ += v * s * dt;
  // d(x, y) / d(v, psi) times dt, with psi in radians.
  Eigen::Matrix2d j;
  j << c * dt, -v * s * dt, s * dt, v * c * dt;
  const double psi_var = deg_to_rad(deg_to_rad(heading_var_deg2));
  p_ += j * Eigen::Vector2d(v_var, psi_var).asDiagonal() * j.transpose();
}

}  // namespace devre::nav_core
