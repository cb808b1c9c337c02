#include "devre/behaviors.h"

namespace devre::behaviors {
namespace {

Range positive_up_to(double hi) { return {0.0, hi, true}; }

}  // namespace

std::string ParamSpec::check(double v) const {
  if (!std::isfinite(v)) return "parameter '" + key + "' not finite";
  if (key == key::kSide && v != 1.0 && v != -1.0) return "parameter 'side' must be 1 (starboard) or -1 (port)";
  if (!range.contains(v)) return "parameter '" + key + "' must be " + range.describe() + (unit.empty() ? "" : " " + unit);
  return "";
}

const std::map<std::string, ParamSpec, std::less<>>& params() {
  static const std::map<std::string, ParamSpec, std::less<>> table = [] {
    std::map<std::string, ParamSpec, std::less<>> t;
    auto add = [&](const char* k, const char* unit, Range r, const char* meaning) { t[k] = ParamSpec{k, unit, meaning, r}; };
    add(key::kDepth, "m", Range::between(0.0, kDeepestOceanM), "absolute depth below the surface (positive down)");
    add(key::kHeading, "deg", Range::between(-360.0, 360.0), "heading from north, clockwise");
    add(key::kX, "m", Range::between(-1e6, 1e6), "north in the world frame {E}");
    add(key::kY, "m", Range::between(-1e6, 1e6), "east in the world frame {E}");
    add(key::kSpeed, "m/s", positive_up_to(20.0), "speed through the water");
    add(key::kRadius, "m", positive_up_to(1e4), "a goal is reached within this distance");
    add(key::kTolerance, "m", positive_up_to(1e4), "a depth is reached within this distance");
    add(key::kFloatingDepth, "m", Range::between(0.0, 100.0), "what navigation reads when the vehicle floats");
    add(key::kDistance, "m", positive_up_to(1e3), "the clearance kept from obstacles");
    add(key::kStandoff, "m", positive_up_to(1e3), "the distance kept from a wall");
    add(key::kSide, "", Range::between(-1.0, 1.0), "the wall's side: 1 starboard, -1 port");
    add(key::kWindow, "s", positive_up_to(3600.0), "the wall tracker's window");
    add(key::kAcquire, "m", positive_up_to(1e3), "echoes further than this are no wall");
    add(key::kTimeout, "s", Range::between(0.0, 1e9), "enabled this long without reaching its goal, it times out (0: never)");
    return t;
  }();
  return table;
}

const ParamSpec* param(std::string_view key) {
  const auto it = params().find(key);
  return it == params().end() ? nullptr : &it->second;
}

std::string check(std::string_view key, double value) {
  const ParamSpec* p = param(key);
  if (p == nullptr) {
    std::string known;
    for (const auto& [k, spec] : params()) known += (known.empty() ? "" : ", ") + k;
    return "unknown parameter '" + std::string(key) + "' (known: " + known + ")";
  }
  return p->check(value);
}

const std::map<std::string, KindSpec, std::less<>>& kinds() {
  using namespace key;
  static const std::map<std::string, KindSpec, std::less<>> table{
      {"keep_heading", {{{kHeading, std::nullopt}}, {"heading_error_deg"}}},
      {"keep_depth", {{{kDepth, std::nullopt}, {kTolerance, 0.3}}, {"depth_error_m"}}},
      {"surface", {{{kTolerance, 0.2}, {kFloatingDepth, 0.0}}, {}}},
      {"go_to_point",
       {{{kX, std::nullopt}, {kY, std::nullopt}, {kDepth, kNoDefault}, {kSpeed, 1.0}, {kRadius, 1.0}},
        {"bearing_error_deg", "distance_m", "speed_goal_mps", "depth_error_m"}}},
      {"avoid_obstacle",
       {{{kDistance, 3.0}}, {"clearance_forward_m", "clearance_port_m", "clearance_starboard_m", "side_balance_m"}, true}},
      {"follow_wall",
       {{{kStandoff, 3.0}, {kSide, 1.0}, {kSpeed, 0.8}, {kWindow, 3.0}, {kAcquire, kNoDefault}},
        {"standoff_error_m", "wall_angle_deg", "range_forward_m", "speed_goal_mps"},
        true}},
      {"teleop", {{}, {"deadman", "joy_surge", "joy_yaw", "joy_heave"}}},
  };
  return table;
}

const std::map<std::string, double, std::less<>>& common_params() {
  static const std::map<std::string, double, std::less<>> common{{key::kTimeout, 0.0}};
  return common;
}

}  // namespace devre::behaviors
