#pragma once
// A campaign's criteria: named checks over one run's topics, each a value taken over a window of
// the run and a verdict on it. Small on purpose (docs/CAMPAIGNS.md):
//
//   criteria:
//     depth_error:                        # the largest |depth - set point| once each set point settled
//       topic: nav/state
//       field: depth_m
//       minus: {topic: control/setpoint, field: depth_m}   # optional: the latest of that field
//       settle_s: 10                      # with minus: skip this long after each change of it
//       take: max_abs                     # max, min, max_abs, mean, first, last, count (default max)
//       below: 0.3                        # one verdict: below, above, at_most, at_least, equals, one_of
//     done: {topic: mission/status, field: state, take: last, one_of: [MISSION_DONE, MISSION_ABORTED]}
//     calm: {topic: safety/status, field: level, take: max, at_most: SAFETY_WARN}   # enums by order
//     short: {run: duration_s, below: 600}                  # the run itself: duration_s
//     after_s / before_s on any of them: the window on the run's clock [s]
//
// Topics and fields are checked against the contract when the campaign loads. No DDS.

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "devre/runtime/config.h"
#include "devre/runtime/introspect.h"

namespace devre::campaign {

// The topic contract as the criteria see it: a topic's type (nullptr: no such topic) and every
// topic's name. The devre executable gives the registry's (the core links no DDS).
struct Contract {
  std::function<const introspect::Type*(const std::string& topic)> type_of;
  std::vector<std::string> topics;
};

struct FieldRef {
  std::string topic, field;                 // field: dotted, a list's item as [i]
  std::vector<std::string> enumerators;     // an enum field's names, in order (empty: a number)
};

struct Criterion {
  enum class Take { kMax, kMin, kMaxAbs, kMean, kFirst, kLast, kCount };
  enum class Verdict { kBelow, kAbove, kAtMost, kAtLeast, kEquals, kOneOf };
  std::string name;
  std::optional<FieldRef> of;               // nullopt: the run itself (run: duration_s)
  std::string run_key;                      // duration_s
  std::optional<FieldRef> minus;
  double settle_s = 0;
  double after_s = 0, before_s = std::numeric_limits<double>::infinity();
  Take take = Take::kMax;
  Verdict verdict = Verdict::kBelow;
  std::vector<double> bounds;               // the verdict's number(s), an enum's names as their index
  ConfigNode at;

  // Reads one criterion, its topics and fields checked against `contract`. Throws ConfigError
  // at `node`.
  static Criterion read(const std::string& name, const ConfigNode& node, const Contract& contract);
  std::string describe() const;             // "max_abs(nav/state.depth_m - control/setpoint.depth_m) < 0.3"
};

// A criterion's outcome in one run.
struct Outcome {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string shown;                        // the value as a user reads it (an enum's name)
  bool pass = false;
  std::string why;                          // on a failure: what did not hold
};

// Feeds a run's samples to its criteria and judges them.
class Judge {
 public:
  explicit Judge(const std::vector<Criterion>& criteria);
  // One sample of `topic`, decoded, at `t_s` on the run's clock. Samples in time order.
  void sample(const std::string& topic, double t_s, const nlohmann::ordered_json& decoded);
  // The run ended at `duration_s`; the outcome of every criterion, in the campaign's order.
  std::vector<Outcome> judge(double duration_s) const;

 private:
  struct State {
    double acc = std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    std::uint64_t n = 0;
    double reference = std::numeric_limits<double>::quiet_NaN();
    double reference_since_s = 0;
  };
  const std::vector<Criterion>& criteria_;
  std::vector<State> state_;
};

// The value at a dotted field path of a decoded sample (an enum as its index among
// `enumerators`); nullopt if absent or not a number.
std::optional<double> field_value(const nlohmann::ordered_json& decoded, const FieldRef& ref);

}  // namespace devre::campaign
