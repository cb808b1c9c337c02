#pragma once
// The mission-to-behaviour contract, without DDS: every behaviour parameter's key, unit, meaning
// and range, and every behaviour kind's parameters with their defaults and the inputs it feeds
// its rules. Declared once here and used by the mission loader (execution/mission.h), the
// executor, the deliberative layer, the reactive layer's behaviours (reactive/behaviors.h), the
// validated read of control/behaviors (devre/runtime/validate.h), `devre check` and the console
// (the web bridge serves it in /api/scenario); docs/CONTROL.md lists the same table (`devre behaviors`).
//
// A parameter's key means one quantity in one frame everywhere: depth_m is an absolute depth
// below the surface (never a change of depth), heading_deg a heading from north, x_m / y_m a
// position in the world frame {E}. The range here is the physical one; a vehicle narrows the
// depth further (its file's max_depth_m, checked where the vehicle is known: the mission loader,
// the set points, the reactive layer).

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "devre/runtime/config.h"
#include "devre/units.h"

namespace devre::behaviors {

// The parameter keys, for code that builds or reads activations.
namespace key {
inline constexpr const char* kDepth = "depth_m";
inline constexpr const char* kHeading = "heading_deg";
inline constexpr const char* kX = "x_m";
inline constexpr const char* kY = "y_m";
inline constexpr const char* kSpeed = "speed_mps";
inline constexpr const char* kRadius = "radius_m";
inline constexpr const char* kTolerance = "tolerance_m";
inline constexpr const char* kFloatingDepth = "floating_depth_m";
inline constexpr const char* kDistance = "distance_m";
inline constexpr const char* kStandoff = "standoff_m";
inline constexpr const char* kSide = "side";
inline constexpr const char* kWindow = "window_s";
inline constexpr const char* kAcquire = "acquire_m";
inline constexpr const char* kTimeout = "timeout_s";
}  // namespace key

struct ParamSpec {
  std::string key;
  std::string unit;     // "m", "deg", "m/s", "s", "" (a choice)
  std::string meaning;
  Range range;          // a value outside it is refused
  // Why `v` cannot be this parameter's value ("" when it can).
  std::string check(double v) const;
};

// Every parameter any behaviour takes, by key.
const std::map<std::string, ParamSpec, std::less<>>& params();
// One parameter's spec; nullptr for a key no behaviour takes.
const ParamSpec* param(std::string_view key);
// Why `value` cannot be the parameter `key` ("" when it can): an unknown key, not finite, out
// of range.
std::string check(std::string_view key, double value);

// A parameter's default in a kind: required (none), optional without a default (NaN: absent),
// or a value.
inline constexpr double kNoDefault = NAN;

struct KindSpec {
  std::map<std::string, std::optional<double>> params;  // key -> default (nullopt: required)
  std::set<std::string> feeds;  // the rule inputs this kind computes (besides depth_m, speed_mps)
  bool needs_sonar = false;
};

// Every behaviour kind, by name.
const std::map<std::string, KindSpec, std::less<>>& kinds();
// The parameters every kind takes besides its own, with their defaults (timeout_s: 0, never).
const std::map<std::string, double, std::less<>>& common_params();

}  // namespace devre::behaviors
