#pragma once
// The reactive layer's situation monitors (paper section 5.2: situation recognition), without
// DDS: each raises its situation once when it begins and is re-armed when it is over.
//   obstacle     a forward sonar echo closer than obstacle_m; over once it is 1 m further
//   nav stale    the navigation estimate silent longer than nav_stale_s; over when it is back
//   sonar stale  a horizontal transducer heard before and silent now; over when all are back
//   bottle low   the air bottle below bottle_low_bar; over 1 bar above it
// (Goals reached and deadlines are the behaviours' own: Behavior::just_reached, just_timed_out.)

#include <optional>
#include <string>
#include <vector>

#include "reactive/behaviors.h"

namespace devre::reactive_core {

struct MonitorConfig {
  std::optional<double> obstacle_m;      // none: no obstacle monitor
  std::optional<double> bottle_low_bar;  // none: no bottle monitor
  double nav_stale_s = 1.0;
};

enum class Situation { kObstacle, kNavStale, kSonarStale, kBottleLow };

struct Raised {
  Situation situation;
  std::string detail;  // human-readable, for the event
};

struct MonitorInputs {
  std::optional<double> nav_age_s;       // none: no estimate ever
  const Echo* forward = nullptr;         // the latest readings (fresh: not stale)
  const Echo* port = nullptr;
  const Echo* starboard = nullptr;
  bool heard[3] = {false, false, false};  // forward, port, starboard ever heard
  std::optional<double> bottle_bar;      // the latest bottle reading, if any
};

class Monitors {
 public:
  explicit Monitors(MonitorConfig config = {}) : config_(config) {}
  const MonitorConfig& config() const { return config_; }
  // What began this cycle.
  std::vector<Raised> update(const MonitorInputs& in);

 private:
  MonitorConfig config_;
  bool obstacle_ = false, nav_stale_ = false, sonar_stale_ = false, bottle_low_ = false;
};

}  // namespace devre::reactive_core
