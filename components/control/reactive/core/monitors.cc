#include "reactive/monitors.h"

#include "devre/text.h"

namespace devre::reactive_core {

std::vector<Raised> Monitors::update(const MonitorInputs& in) {
  std::vector<Raised> raised;
  // Navigation stale: once when it falls silent, re-armed when it comes back.
  const bool nav_stale = in.nav_age_s && *in.nav_age_s > config_.nav_stale_s;
  if (nav_stale && !nav_stale_) raised.push_back({Situation::kNavStale, line_format("nav/state silent for %.1f s", *in.nav_age_s)});
  nav_stale_ = nav_stale;
  // Sonar stale: a horizontal transducer heard before and silent now.
  const Echo* echoes[3] = {in.forward, in.port, in.starboard};
  static constexpr const char* kRoles[3] = {"forward", "port", "starboard"};
  std::string silent;
  for (int i = 0; i < 3; ++i) {
    if (in.heard[i] && echoes[i] != nullptr && !echoes[i]->fresh) silent += std::string(silent.empty() ? "" : ", ") + kRoles[i];
  }
  if (!silent.empty() && !sonar_stale_) raised.push_back({Situation::kSonarStale, "sensors/sonar silent: " + silent});
  sonar_stale_ = !silent.empty();
  // Obstacle ahead: a forward echo closer than obstacle_m; re-armed once it is 1 m further.
  if (config_.obstacle_m && in.forward != nullptr && in.forward->fresh) {
    const double range = in.forward->seen_m();
    if (range < *config_.obstacle_m && !obstacle_) {
      obstacle_ = true;
      raised.push_back({Situation::kObstacle,
                        line_format("forward sonar: echo at %.2f m (closer than %.2f m)", range, *config_.obstacle_m)});
    } else if (range >= *config_.obstacle_m + 1.0) {
      obstacle_ = false;
    }
  }
  // Bottle low: below the limit; re-armed 1 bar above it.
  if (config_.bottle_low_bar && in.bottle_bar) {
    if (*in.bottle_bar < *config_.bottle_low_bar && !bottle_low_) {
      bottle_low_ = true;
      raised.push_back({Situation::kBottleLow,
                        line_format("air bottle at %.2f bar (below %.2f bar)", *in.bottle_bar, *config_.bottle_low_bar)});
    } else if (*in.bottle_bar > *config_.bottle_low_bar + 1.0) {
      bottle_low_ = false;
    }
  }
  return raised;
}

}  // namespace devre::reactive_core
