#pragma once
// setpoints: a timed list of set points, standing in for the control execution layer in
// experiments such as the paper's experiment 1 (alternate depths 1, 3 and 4 m).
//
//   writes  control/setpoint at rate_hz
//   params  rate_hz      [Hz], default 5
//           heading_deg  heading to hold throughout, optional (no heading control without it)
//           surge_mps    surge speed to hold, optional
//           steps        list of {at_s, depth_m, heading_deg}: from at_s on (time since
//                        activation) the depth set point is depth_m and, where given, the heading
//                        set point heading_deg (else the one before, or heading_deg above); at_s
//                        strictly increasing, the first at 0
//           repeat       start again after the last step's hold, default false
//           hold_last_s  how long the last step lasts when repeating [s], default: the first
//                        interval

#include <optional>
#include <vector>

#include "devre/runtime/component.h"

namespace devre {

class SetpointsComponent final : public Component {
 public:
  struct Step {
    double at_s, depth_m;
    std::optional<double> heading_deg;
  };
  void configure(const ComponentConfig& config) override;
  void activate(Context& ctx) override;
  void step(Context& ctx) override;
  void shutdown() override { out_.reset(); }
  double rate_hz() const override { return rate_hz_; }

  // The depth set point at time t since activation.
  double depth_at(double t_s) const;
  // The heading set point at time t since activation (nullopt: no heading control).
  std::optional<double> heading_at(double t_s) const;

 private:
  double rate_hz_ = 5.0;
  std::optional<double> heading_deg_, surge_mps_;
  std::vector<Step> steps_;
  bool repeat_ = false;
  double cycle_s_ = 0.0;
  std::int64_t start_ns_ = 0;
  Writer<control::Setpoint> out_;
};

}  // namespace devre
