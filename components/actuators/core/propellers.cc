#include "actuators/propellers.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace devre::actuators_core {

Propellers::Propellers(std::vector<PropellerLimits> limits) : limits_(std::move(limits)) {
  for (const auto& l : limits_) {
    if (!(l.max_omega_radps > 0) || !(l.max_slew_radps2 > 0)) {
      throw std::invalid_argument("propeller limits must be > 0");
    }
  }
  target_.assign(limits_.size(), 0.0);
  applied_.assign(limits_.size(), 0.0);
  clipped_.assign(limits_.size(), false);
  slewing_.assign(limits_.size(), false);
}

void Propellers::command(const std::vector<double>& omega_radps) {
  if (omega_radps.size() != limits_.size()) {
    throw std::invalid_argument(std::to_string(omega_radps.size()) + " set points for " +
                                std::to_string(limits_.size()) + " propellers");
  }
  for (const double w : omega_radps) {
    if (!std::isfinite(w)) throw std::invalid_argument("set point not finite");
  }
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const double m = limits_[i].max_omega_radps;
    target_[i] = std::clamp(omega_radps[i], -m, m);
    clipped_[i] = target_[i] != omega_radps[i];
  }
}

void Propellers::stop() {
  std::fill(target_.begin(), target_.end(), 0.0);
  std::fill(clipped_.begin(), clipped_.end(), false);
}

void Propellers::advance(double dt_s) {
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const double max_step = limits_[i].max_slew_radps2 * std::max(dt_s, 0.0);
    const double wanted = target_[i] - applied_[i];
    const double delta = std::clamp(wanted, -max_step, max_step);
    applied_[i] += delta;
    slewing_[i] = delta != wanted;
  }
}

std::vector<bool> Propellers::limited() const {
  std::vector<bool> out(limits_.size());
  for (std::size_t i = 0; i < limits_.size(); ++i) out[i] = clipped_[i] || slewing_[i];
  return out;
}

}  // namespace devre::actuators_core
