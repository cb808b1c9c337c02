#pragma once
// setpoints: a timed list of set points, standing in for the control execution layer in
// experiments such as the paper's experiment 1 (alternate depths 1, 3 and 4 m).
//
//   writes  control/setpoint at rate_hz
//   params  rate_hz      [Hz], default 5
//           heading_deg, surge_mps, steps, repeat, hold_last_s: the schedule
//                        (setpoints/schedule.h); depths no deeper than the vehicle file's
//                        max_depth_m
// The schedule's time is the time since activation.

#include <optional>

#include "devre/runtime/node.h"
#include "setpoints/schedule.h"

namespace devre {

class SetpointsComponent final : public Component {
  DEVRE_NODE_HOOKS;

 private:
  std::optional<setpoints_core::Schedule> schedule_;
  std::int64_t start_ns_ = 0;
  Writer<control::Setpoint> out_;
};

}  // namespace devre
