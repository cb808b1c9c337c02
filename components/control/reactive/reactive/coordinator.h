#pragma once
// The cooperative coordinator of the reactive layer: merges the proposals of the active
// behaviours into one set point per axis. No DDS.
//
// Merge rule, per axis (turn_deg, surge_mps, dive_m):
//   - a proposal counts on an axis if its value there is finite and its activation is above 0;
//   - if any counting proposal is dominant (a safety behaviour: avoid, surface), only the
//     dominant ones count on that axis;
//   - the axis' value is the mean of the counting values weighted by activation x priority;
//   - an axis nobody counts on is uncontrolled (left out: the low level does not act on it).
// Worked example in docs/ARCHITECTURE.md.

#include <map>
#include <string>
#include <vector>

namespace devre::reactive_core {

struct Proposal {
  std::string behavior;
  double priority = 1.0;    // > 0
  bool dominant = false;    // safety: when it counts on an axis, it alone decides it
  double activation = 0.0;  // [0, 1], the firing degree of its rules
  std::map<std::string, double> outputs;  // axis -> proposed value (NaN: no opinion)
};

struct Decision {
  double value = 0.0;
  double weight = 0.0;             // sum of activation x priority of what counted
  bool dominated = false;          // a dominant behaviour decided it
  std::vector<std::string> from;   // the behaviours that counted
};

std::map<std::string, Decision> coordinate(const std::vector<Proposal>& proposals);

}  // namespace devre::reactive_core
