#pragma once
// The virtual propellers (no DDS): each follows its set point within its top speed and at most
// its slew rate; `stop()` sends every set point to zero (silence on the safety topic). The
// thrusters component is a thin shell around this.

#include <cstddef>
#include <stdexcept>
#include <vector>

namespace devre::actuators_core {

struct PropellerLimits {
  double max_omega_radps;  // > 0
  double max_slew_radps2;  // > 0
};

class Propellers {
 public:
  explicit Propellers(std::vector<PropellerLimits> limits);

  std::size_t size() const { return limits_.size(); }
  // New set points [rad/s], one per propeller; clipped to the top speed. Throws
  // std::invalid_argument on a wrong count or a value that is not finite (the component rejects
  // those before).
  void command(const std::vector<double>& omega_radps);
  // Every set point to zero.
  void stop();
  // Moves each propeller towards its set point for dt_s at most its slew rate.
  void advance(double dt_s);

  const std::vector<double>& applied() const { return applied_; }
  const std::vector<double>& targets() const { return target_; }
  // Per propeller: not where it was told to be (clipped to the top speed, or still slewing).
  std::vector<bool> limited() const;

 private:
  std::vector<PropellerLimits> limits_;
  std::vector<double> target_, applied_;
  std::vector<bool> clipped_, slewing_;
};

}  // namespace devre::actuators_core
