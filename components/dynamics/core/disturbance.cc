#include "dynamics/disturbance.h"

#include <cmath>
#include <stdexcept>

namespace devre::dynamics {

Disturbance::Disturbance(const DisturbanceParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  if (!(params_.time_constant_s > 0.0) || !std::isfinite(params_.time_constant_s)) {
    throw std::invalid_argument("disturbance time constant must be positive and finite");
  }
  for (int i = 0; i < 6; ++i) {
    if (!(params_.sigma(i) >= 0.0) || !std::isfinite(params_.sigma(i))) {
      throw std::invalid_argument("disturbance standard deviations must be finite and not negative");
    }
    b_(i) = params_.sigma(i) * normal_(rng_);  // stationary from the start
  }
}

const Eigen::Matrix<double, 6, 1>& Disturbance::advance(double dt_s) {
  if (dt_s != dt_s_) {
    dt_s_ = dt_s;
    a_ = std::exp(-dt_s / params_.time_constant_s);
    b_gain_ = std::sqrt(1.0 - a_ * a_);
  }
  for (int i = 0; i < 6; ++i) b_(i) = a_ * b_(i) + params_.sigma(i) * b_gain_ * normal_(rng_);
  return b_;
}

}  // namespace devre::dynamics
