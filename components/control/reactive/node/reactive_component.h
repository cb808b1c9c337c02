#pragma once
// reactive: the reactive layer of O2CA2 (paper section 5.2): behaviours with fuzzy rules, merged
// by the cooperative coordinator into the one set point.
//
//   reads   nav/state, control/behaviors (enable/disable, priority, parameters)
//   writes  control/setpoint, control/behavior_status (at rate_hz), mission/events (monitors:
//           EVENT_POSITION_REACHED when a go_to_point comes within its radius, EVENT_DEPTH_REACHED
//           when a keep_depth comes within its tolerance; once per goal)
//   params  rate_hz      [Hz], default 10
//           rules_dir    where the rule files are, relative to the scenario file; default
//                        rules/ beside the scenario
//           behaviors    {NAME: {kind, rules, priority, dominant, enabled, <kind's parameters>}}
//                        kinds and parameters: reactive/behaviors.h; rules default <kind>.fll
//           on           event handlers: {position_reached | depth_reached:
//                        {enable: [NAME...], disable: [NAME...]}}, the pre-programmed reaction
//                        to this component's own monitors (e.g. there -> surface)
// A behaviour command is the complete set (a behaviour not listed is turned off); one naming an
// unknown behaviour or parameter, or a bad value, is rejected and counted as a whole, and the
// configuration in force stays.

#include <map>
#include <optional>
#include <vector>

#include "devre/runtime/component.h"
#include "reactive/behaviors.h"

namespace devre {

class ReactiveComponent final : public Component {
 public:
  void configure(const ComponentConfig& config) override;
  void activate(Context& ctx) override;
  void step(Context& ctx) override;
  void shutdown() override;
  double rate_hz() const override { return rate_hz_; }

 private:
  void apply(Context& ctx, const control::BehaviorCommand& command);
  struct Reaction {
    std::vector<std::string> enable, disable;
  };

  double rate_hz_ = 10.0;
  std::vector<reactive_core::BehaviorConfig> configs_;
  std::vector<reactive_core::Behavior> behaviors_;
  std::optional<nav::NavState> nav_;
  Reader<nav::NavState> nav_in_;
  Reader<control::BehaviorCommand> commands_in_;
  Writer<control::Setpoint> setpoint_out_;
  Writer<control::BehaviorStatus> status_out_;
  Writer<mission::MissionEvent> events_out_;
  std::string task_id_;
  std::map<int, Reaction> on_;  // mission::EventKind -> reaction
};

}  // namespace devre
