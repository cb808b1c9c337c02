#include "setpoints_component.h"

#include <cmath>

namespace devre {

void SetpointsComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "heading_deg", "surge_mps", "steps", "repeat", "hold_last_s"});
  rate_hz_ = s.number_or("rate_hz", 5.0, {0.0, 100.0, true});
  if (s.has("heading_deg")) heading_deg_ = s.number("heading_deg", {0.0, 360.0, false});
  if (s.has("surge_mps")) surge_mps_ = s.number("surge_mps", Range::between(-3.0, 3.0));
  repeat_ = s.boolean_or("repeat", false);
  steps_.clear();
  const ConfigNode list = s.child("steps");
  for (const auto& item : list.items()) {
    item.allow_keys({"at_s", "depth_m", "heading_deg"});
    Step st{item.number("at_s", Range::at_least(0.0)), item.number("depth_m", Range::between(0.0, 200.0)), std::nullopt};
    if (item.has("heading_deg")) st.heading_deg = item.number("heading_deg", {0.0, 360.0, false});
    if (steps_.empty() && st.at_s != 0.0) item.fail("at_s", "the first step must be at 0 s");
    if (!steps_.empty() && st.at_s <= steps_.back().at_s) item.fail("at_s", "must be later than the step before");
    steps_.push_back(st);
  }
  if (steps_.empty()) list.fail("", "needs at least one step");
  const double first_interval = steps_.size() > 1 ? steps_[1].at_s : 60.0;
  cycle_s_ = steps_.back().at_s + s.number_or("hold_last_s", first_interval, Range::positive());
}

double SetpointsComponent::depth_at(double t) const {
  if (repeat_) t = std::fmod(t, cycle_s_);
  double depth = steps_.front().depth_m;
  for (const auto& st : steps_) {
    if (t >= st.at_s) depth = st.depth_m;
  }
  return depth;
}

std::optional<double> SetpointsComponent::heading_at(double t) const {
  if (repeat_) t = std::fmod(t, cycle_s_);
  std::optional<double> heading = heading_deg_;
  for (const auto& st : steps_) {
    if (t >= st.at_s && st.heading_deg) heading = st.heading_deg;
  }
  return heading;
}

void SetpointsComponent::activate(Context& ctx) {
  out_ = ctx.bus().writer(topics::kSetpoint, ctx.identity());
  start_ns_ = ctx.now_ns();
}

void SetpointsComponent::step(Context& ctx) {
  control::Setpoint sp;
  sp.depth_active(true);
  const double t = ns_to_s(ctx.now_ns() - start_ns_);
  sp.depth_m(depth_at(t));
  const auto heading = heading_at(t);
  sp.heading_active(heading.has_value());
  sp.heading_deg(heading.value_or(0.0));
  sp.surge_active(surge_mps_.has_value());
  sp.surge_mps(surge_mps_.value_or(0.0));
  out_.write(sp);
}

}  // namespace devre
