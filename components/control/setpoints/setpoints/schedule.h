#pragma once
// The set-point schedule of the setpoints component, without DDS: a timed list of depth (and
// heading) set points with a surge speed held throughout, optionally repeated.
//
// Params (the component's section; read and checked in one place, from_config):
//   heading_deg  heading to hold throughout, optional (no heading control without it) [deg, 0..360]
//   surge_mps    surge speed to hold, optional [m/s, -3..3]
//   steps        list of {at_s, depth_m, heading_deg}: from at_s on (time since the start) the
//                depth set point is depth_m and, where given, the heading set point heading_deg
//                (else the one before, or heading_deg above); at_s strictly increasing, the first
//                at 0; depth_m in [0, the vehicle's maximum operating depth]
//   repeat       start again after the last step's hold, default false
//   hold_last_s  how long the last step lasts when repeating [s], default: the first interval
// Reads: the time since the start. Writes: the set point at that time (at()).

#include <optional>
#include <vector>

#include "devre/runtime/config.h"

namespace devre::setpoints_core {

struct Step {
  double at_s = 0.0, depth_m = 0.0;
  std::optional<double> heading_deg;
};

struct ScheduleParams {
  std::optional<double> heading_deg, surge_mps;
  std::vector<Step> steps;
  bool repeat = false;
  double hold_last_s = 0.0;  // the last step's length when repeating (> 0)

  // ConfigErrors at the key; max_depth_m is the vehicle's rating (its file's max_depth_m).
  // Does not reject unknown keys of the section (the component's other keys).
  static ScheduleParams from_config(const ConfigNode& section, double max_depth_m);
  static std::vector<std::string> config_keys();
};

struct Setpoint {
  double depth_m = 0.0;
  std::optional<double> heading_deg, surge_mps;  // nullopt: that axis is not controlled
};

class Schedule {
 public:
  explicit Schedule(ScheduleParams params);
  // The set point at t_s since the start.
  Setpoint at(double t_s) const;
  double depth_at(double t_s) const;
  std::optional<double> heading_at(double t_s) const;
  const ScheduleParams& params() const { return params_; }

 private:
  double local_time(double t_s) const;
  ScheduleParams params_;
  double cycle_s_ = 0.0;
};

}  // namespace devre::setpoints_core
