#include "sensors/echo_gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace devre::sensors {

void EchoGateParams::validate() const {
  if (!(std::isfinite(jump_m) && jump_m > 0.0)) throw std::invalid_argument("jump_m must be finite and > 0");
  if (window < 1) throw std::invalid_argument("window must be >= 1");
  if (confirm < 1) throw std::invalid_argument("confirm must be >= 1");
  if (max_held < 1) throw std::invalid_argument("max_held must be >= 1");
  if (!(std::isfinite(max_gap_s) && max_gap_s > 0.0)) throw std::invalid_argument("max_gap_s must be finite and > 0");
}

EchoGateParams EchoGateParams::from_config(const ConfigNode& node) {
  node.allow_keys({"jump_m", "window", "confirm", "max_held", "max_gap_s"});
  EchoGateParams p;
  p.jump_m = node.number_or("jump_m", p.jump_m, Range::positive());
  p.window = static_cast<int>(node.integer_or("window", p.window, Range::between(1, 100)));
  p.confirm = static_cast<int>(node.integer_or("confirm", p.confirm, Range::between(1, 100)));
  p.max_held = static_cast<int>(node.integer_or("max_held", p.max_held, Range::between(1, 100)));
  p.max_gap_s = node.number_or("max_gap_s", p.max_gap_s, Range::positive());
  return p;
}

EchoGate::EchoGate(const EchoGateParams& params) : params_(params) { params_.validate(); }

void EchoGate::reset() {
  recent_.clear();
  suspects_.clear();
  held_in_a_row_ = 0;
}

double EchoGate::median() const {
  std::vector<double> v(recent_.begin(), recent_.end());
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

bool EchoGate::accept(double t_s, double range_m) {
  if (!recent_.empty() && t_s - last_t_s_ > params_.max_gap_s) reset();
  last_t_s_ = t_s;
  if (!recent_.empty() && range_m > median() + params_.jump_m) {
    // A suspect: a real change only if `confirm` suspects in a row agree with each other (a new
    // surface); glitches are independent draws and do not.
    if (!suspects_.empty() && std::abs(range_m - suspects_.front()) > params_.jump_m) suspects_.clear();
    suspects_.push_back(range_m);
    if (static_cast<int>(suspects_.size()) < params_.confirm && held_in_a_row_ + 1 < params_.max_held) {
      ++held_back_;
      ++held_in_a_row_;
      return false;
    }
    // Agreeing suspects, or the max_held-th in a row (a surface too scattered to agree, which
    // must not silence the transducer): the new surface, starting from its echoes.
    recent_.assign(suspects_.begin(), suspects_.end());
    suspects_.clear();
  } else {
    suspects_.clear();
    recent_.push_back(range_m);
  }
  while (static_cast<int>(recent_.size()) > params_.window) recent_.pop_front();
  held_in_a_row_ = 0;
  ++passed_;
  return true;
}

}  // namespace devre::sensors
