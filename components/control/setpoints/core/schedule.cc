#include "setpoints/schedule.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace devre::setpoints_core {

std::vector<std::string> ScheduleParams::config_keys() {
  return {"heading_deg", "surge_mps", "steps", "repeat", "hold_last_s"};
}

ScheduleParams ScheduleParams::from_config(const ConfigNode& s, double max_depth_m) {
  ScheduleParams p;
  if (s.has("heading_deg")) p.heading_deg = s.number("heading_deg", {0.0, 360.0, false});
  if (s.has("surge_mps")) p.surge_mps = s.number("surge_mps", Range::between(-3.0, 3.0));
  p.repeat = s.boolean_or("repeat", false);
  const ConfigNode list = s.child("steps");
  for (const auto& item : list.items()) {
    item.allow_keys({"at_s", "depth_m", "heading_deg"});
    Step st{item.number("at_s", Range::at_least(0.0)), item.number("depth_m", Range::between(0.0, max_depth_m)),
            std::nullopt};
    if (item.has("heading_deg")) st.heading_deg = item.number("heading_deg", {0.0, 360.0, false});
    if (p.steps.empty() && st.at_s != 0.0) item.fail("at_s", "the first step must be at 0 s");
    if (!p.steps.empty() && st.at_s <= p.steps.back().at_s) item.fail("at_s", "must be later than the step before");
    p.steps.push_back(st);
  }
  if (p.steps.empty()) list.fail("", "needs at least one step");
  const double first_interval = p.steps.size() > 1 ? p.steps[1].at_s : 60.0;
  p.hold_last_s = s.number_or("hold_last_s", first_interval, Range::positive());
  return p;
}

Schedule::Schedule(ScheduleParams params) : params_(std::move(params)) {
  if (params_.steps.empty()) throw std::invalid_argument("a schedule needs at least one step");
  if (!(params_.hold_last_s > 0.0)) throw std::invalid_argument("hold_last_s must be > 0");
  cycle_s_ = params_.steps.back().at_s + params_.hold_last_s;
}

double Schedule::local_time(double t_s) const { return params_.repeat ? std::fmod(t_s, cycle_s_) : t_s; }

double Schedule::depth_at(double t_s) const {
  const double t = local_time(t_s);
  double depth = params_.steps.front().depth_m;
  for (const auto& st : params_.steps) {
    if (t >= st.at_s) depth = st.depth_m;
  }
  return depth;
}

std::optional<double> Schedule::heading_at(double t_s) const {
  const double t = local_time(t_s);
  std::optional<double> heading = params_.heading_deg;
  for (const auto& st : params_.steps) {
    if (t >= st.at_s && st.heading_deg) heading = st.heading_deg;
  }
  return heading;
}

Setpoint Schedule::at(double t_s) const { return {depth_at(t_s), heading_at(t_s), params_.surge_mps}; }

}  // namespace devre::setpoints_core
