#include "devre/runtime/validate.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "devre/behaviors.h"
#include "devre/units.h"

namespace devre {
namespace {

using Result = std::optional<Invalid>;

// The first of (name, value) that is not finite.
Result finite(std::initializer_list<std::pair<const char*, double>> fields) {
  for (const auto& [name, v] : fields) {
    if (!std::isfinite(v)) return Invalid{name, "not finite"};
  }
  return std::nullopt;
}

Result in_range(const char* name, double v, double lo, double hi, const std::string& range) {
  if (!std::isfinite(v)) return Invalid{name, "not finite"};
  if (v < lo || v > hi) return Invalid{name, "outside " + range};
  return std::nullopt;
}

Result vec(const char* name, const common::Vector3& v) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) return Invalid{name, "not finite"};
  return std::nullopt;
}

template <typename E>
Result known(const char* name, E value, E last) {
  const auto v = static_cast<long long>(value);
  if (v < 0 || v > static_cast<long long>(last)) {
    return Invalid{name, "unknown value " + std::to_string(v) + " (allowed: 0-" +
                             std::to_string(static_cast<long long>(last)) + ")"};
  }
  return std::nullopt;
}

Result first(std::initializer_list<Result> results) {
  for (const auto& r : results) {
    if (r) return r;
  }
  return std::nullopt;
}

Result setpoint_fields(const control::Setpoint& s, const std::string& prefix) {
  static const Range depth = behaviors::param(behaviors::key::kDepth)->range;  // one depth range, the contract's (looked up once)
  auto r = first({in_range("depth_m", s.depth_m(), depth.min, depth.max, depth.describe() + " m"),
                  in_range("heading_deg", s.heading_deg(), 0.0, 360.0, "[0, 360] deg"),
                  in_range("surge_mps", s.surge_mps(), -10.0, 10.0, "[-10, 10] m/s"),
                  in_range("sway_mps", s.sway_mps(), -10.0, 10.0, "[-10, 10] m/s")});
  if (r) r->field = prefix + r->field;
  return r;
}

Result activations(const std::vector<control::BehaviorActivation>& list, const std::string& prefix) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& b = list[i];
    const std::string at = prefix + "[" + std::to_string(i) + "].";
    if (!std::isfinite(b.priority()) || b.priority() < 0) return Invalid{at + "priority", "not finite or negative"};
    for (std::size_t k = 0; k < b.parameters().size(); ++k) {
      // The contract's parameter (devre/behaviors.h): a known key, a finite value in its range.
      const auto& p = b.parameters()[k];
      if (const std::string why = behaviors::check(p.key(), p.value()); !why.empty()) {
        return Invalid{at + "parameters[" + std::to_string(k) + "] " + p.key(), why};
      }
    }
  }
  return std::nullopt;
}

Result task(const mission::Task& t, const std::string& prefix) {
  auto r = first({known("kind", t.kind(), mission::TASK_BEHAVIORS), vec("target_E_m", t.target_E_m()),
                  finite({{"speed_mps", t.speed_mps()},
                          {"tolerance_m", t.tolerance_m()},
                          {"standoff_m", t.standoff_m()},
                          {"duration_s", t.duration_s()},
                          {"timeout_s", t.timeout_s()}}),
                  activations(t.behaviors(), "behaviors")});
  if (r) r->field = prefix + r->field;
  return r;
}

}  // namespace

Result invalid(const sim::State& s) {
  return first({vec("position_E_m", s.position_E_m()),
                finite({{"orientation.roll_rad", s.orientation().roll_rad()},
                        {"orientation.pitch_rad", s.orientation().pitch_rad()},
                        {"orientation.yaw_rad", s.orientation().yaw_rad()}}),
                vec("linear_velocity_G_mps", s.linear_velocity_G_mps()),
                vec("angular_velocity_G_radps", s.angular_velocity_G_radps()),
                vec("linear_accel_G_mps2", s.linear_accel_G_mps2()),
                vec("angular_accel_G_radps2", s.angular_accel_G_radps2()),
                vec("water_current_E_mps", s.water_current_E_mps())});
}

Result invalid(const sim::Contact& s) {
  return first({vec("position_E_m", s.position_E_m()), finite({{"speed_mps", s.speed_mps()}})});
}

Result invalid(const sim::AppliedThrusters& s) {
  for (std::size_t i = 0; i < s.omega_radps().size(); ++i) {
    if (!std::isfinite(s.omega_radps()[i])) return Invalid{"omega_radps[" + std::to_string(i) + "]", "not finite"};
  }
  return std::nullopt;
}

Result invalid(const system::Clock& s) {
  if (s.scenario_time_ns() < 0) return Invalid{"scenario_time_ns", "negative"};
  return first({in_range("rate", s.rate(), 0.0, 1e9, "[0, 1e9]"), known("phase", s.phase(), system::CLOCK_STOP)});
}

Result invalid(const sensors::Heading& s) {
  if (!std::isfinite(s.heading_deg())) return Invalid{"heading_deg", "not finite"};
  if (s.heading_deg() < 0.0 || s.heading_deg() >= 360.0) return Invalid{"heading_deg", "outside [0, 360)"};
  return std::nullopt;
}

Result invalid(const sensors::WaterSpeed& s) {
  return in_range("speed_mps", s.speed_mps(), -20.0, 20.0, "[-20, 20] m/s");
}

Result invalid(const sensors::Pressure& s) {
  if (!std::isfinite(s.pressure_bar())) return Invalid{"pressure_bar", "not finite"};
  if (s.pressure_bar() <= 0.0 || s.pressure_bar() > 200.0) return Invalid{"pressure_bar", "outside (0, 200] bar"};
  return std::nullopt;
}

Result invalid(const sensors::BottlePressure& s) {
  return in_range("pressure_bar", s.pressure_bar(), 0.0, 400.0, "[0, 400] bar");
}

Result invalid(const sensors::SonarRange& s) {
  return first({known("status", s.status(), sensors::RANGE_BLANKED),
                in_range("min_range_m", s.min_range_m(), 0.0, 1000.0, "[0, 1000] m"),
                in_range("max_range_m", s.max_range_m(), 0.0, 1000.0, "[0, 1000] m"),
                s.status() == sensors::RANGE_ECHO ? in_range("range_m", s.range_m(), 0.0, 1000.0, "[0, 1000] m")
                                                  : std::nullopt,
                in_range("aperture_deg", s.aperture_deg(), 0.0, 180.0, "[0, 180] deg"),
                vec("mount_G_m", s.mount_G_m()), vec("axis_G", s.axis_G())});
}

Result invalid(const actuators::ThrusterCommand& s) {
  for (std::size_t i = 0; i < s.omega_radps().size(); ++i) {
    if (!std::isfinite(s.omega_radps()[i])) return Invalid{"omega_radps[" + std::to_string(i) + "]", "not finite"};
  }
  return std::nullopt;
}

Result invalid(const nav::NavState& s) {
  auto r = first({finite({{"x_m", s.x_m()}, {"y_m", s.y_m()}, {"depth_rate_mps", s.depth_rate_mps()},
                          {"yaw_rate_degps", s.yaw_rate_degps()}}),
                  // An estimate may read above the surface (an offset not yet calibrated away).
                  in_range("depth_m", s.depth_m(), -100.0, kDeepestOceanM, Range::between(-100.0, kDeepestOceanM).describe() + " m"),
                  in_range("speed_mps", s.speed_mps(), -20.0, 20.0, "[-20, 20] m/s")});
  if (r) return r;
  if (!std::isfinite(s.heading_deg()) || s.heading_deg() < 0.0 || s.heading_deg() >= 360.0) {
    return Invalid{"heading_deg", "not finite or outside [0, 360)"};
  }
  for (std::size_t i = 0; i < s.covariance().size(); ++i) {
    if (!std::isfinite(s.covariance()[i])) return Invalid{"covariance[" + std::to_string(i) + "]", "not finite"};
  }
  return std::nullopt;
}

Result invalid(const nav::Calibration& s) {
  auto r = known("kind", s.kind(), nav::CALIBRATE_RESET_POSITION);
  if (r) return r;
  switch (s.kind()) {
    case nav::CALIBRATE_ZERO_DEPTH_HERE: return std::nullopt;
    case nav::CALIBRATE_ZERO_DEPTH_VALUE:
      if (!std::isfinite(s.zero_depth_pressure_bar()) || s.zero_depth_pressure_bar() <= 0.0 ||
          s.zero_depth_pressure_bar() > 10.0) {
        return Invalid{"zero_depth_pressure_bar", "not in (0, 10] bar"};
      }
      return std::nullopt;
    case nav::CALIBRATE_RESET_POSITION: return finite({{"x_m", s.x_m()}, {"y_m", s.y_m()}});
  }
  return std::nullopt;
}

Result invalid(const control::Setpoint& s) { return setpoint_fields(s, ""); }

Result invalid(const control::BehaviorCommand& s) { return activations(s.behaviors(), "behaviors"); }

Result invalid(const control::BehaviorStatus& s) {
  for (std::size_t i = 0; i < s.behaviors().size(); ++i) {
    const auto& b = s.behaviors()[i];
    const std::string at = "behaviors[" + std::to_string(i) + "].";
    if (!std::isfinite(b.activation()) || b.activation() < 0 || b.activation() > 1) {
      return Invalid{at + "activation", "not in [0, 1]"};
    }
    if (auto r = setpoint_fields(b.contribution(), at + "contribution.")) return r;
  }
  return std::nullopt;
}

Result invalid(const control::Teleop& s) {
  return first({in_range("surge", s.surge(), -1.0, 1.0, "[-1, 1]"), in_range("sway", s.sway(), -1.0, 1.0, "[-1, 1]"),
                in_range("heave", s.heave(), -1.0, 1.0, "[-1, 1]"), in_range("yaw", s.yaw(), -1.0, 1.0, "[-1, 1]")});
}

Result invalid(const mission::MissionPlan& s) {
  for (std::size_t i = 0; i < s.tasks().size(); ++i) {
    if (auto r = task(s.tasks()[i], "tasks[" + std::to_string(i) + "].")) return r;
  }
  for (std::size_t i = 0; i < s.transitions().size(); ++i) {
    if (auto r = known("on", s.transitions()[i].on(), mission::EVENT_SAFETY)) {
      r->field = "transitions[" + std::to_string(i) + "]." + r->field;
      return r;
    }
  }
  return finite({{"estimated_cost", s.estimated_cost()}});
}

Result invalid(const mission::MissionStatus& s) {
  return first({known("state", s.state(), mission::MISSION_ABORTED),
                finite({{"task_elapsed_s", s.task_elapsed_s()}}),
                in_range("task_progress", s.task_progress(), 0.0, 1.0, "[0, 1]")});
}

Result invalid(const mission::MissionEvent& s) { return known("kind", s.kind(), mission::EVENT_SAFETY); }

Result invalid(const mission::MissionRequest& s) {
  auto r = known("kind", s.kind(), mission::REQUEST_REPLAN);
  if (r || s.kind() != mission::REQUEST_ADD_TASK) return r;
  return task(s.new_task(), "new_task.");
}

Result invalid(const world::LocalMap& s) {
  if (!std::isfinite(s.resolution_m()) || s.resolution_m() <= 0) return Invalid{"resolution_m", "not finite or <= 0"};
  if (auto r = finite({{"origin_x_m", s.origin_x_m()}, {"origin_y_m", s.origin_y_m()}})) return r;
  if (static_cast<std::uint64_t>(s.size_x()) * s.size_y() != s.occupancy().size()) {
    return Invalid{"occupancy", "has " + std::to_string(s.occupancy().size()) + " cells, not size_x * size_y"};
  }
  return std::nullopt;
}

Result invalid(const system::SourceSelection& s) {
  for (std::size_t i = 0; i < s.entries().size(); ++i) {
    if (auto r = known("mode", s.entries()[i].mode(), system::SOURCE_MODE_REPLAY)) {
      r->field = "entries[" + std::to_string(i) + "]." + r->field;
      return r;
    }
  }
  return std::nullopt;
}

Result invalid(const system::Health& s) {
  return first({known("state", s.state(), system::STATE_FINISHED), finite({{"uptime_s", s.uptime_s()}})});
}

Result invalid(const system::FaultList& s) {
  for (std::size_t i = 0; i < s.faults().size(); ++i) {
    const auto& f = s.faults()[i];
    const std::string at = "faults[" + std::to_string(i) + "].";
    if (f.device().empty()) return Invalid{at + "device", "empty"};
    if (f.start_ns() < 0) return Invalid{at + "start_ns", "negative"};
    if (f.end_ns() <= f.start_ns()) return Invalid{at + "end_ns", "not after start_ns"};
    if (!std::isfinite(f.value())) return Invalid{at + "value", "not finite"};
    if (f.thruster() < -1) return Invalid{at + "thruster", "below -1"};
  }
  return std::nullopt;
}

Result invalid(const safety::SafetyStatus& s) {
  if (auto r = known("level", s.level(), safety::SAFETY_EMERGENCY)) return r;
  for (std::size_t i = 0; i < s.trips().size(); ++i) {
    if (auto r = known("level", s.trips()[i].level(), safety::SAFETY_EMERGENCY)) {
      r->field = "trips[" + std::to_string(i) + "]." + r->field;
      return r;
    }
  }
  return std::nullopt;
}

Result invalid(const safety::SafetyRequest& s) { return known("kind", s.kind(), safety::SAFETY_RESET); }

Result invalid(const system::RecorderCommand& s) {
  (void)s;  // strings and a boolean: nothing that can be out of range
  return std::nullopt;
}

Result invalid(const system::LockstepAck& s) { return known("phase", s.phase(), system::LOCKSTEP_FAULT); }

Result invalid(const comms::AcousticPacket& s) {
  if (s.from_modem().empty()) return Invalid{"from_modem", "empty: which modem sends it"};
  if (s.from_modem() == s.to_modem()) return Invalid{"to_modem", "the sending modem itself"};
  return std::nullopt;
}

Result invalid(const comms::AcousticReception& s) {
  if (!std::isfinite(s.range_m()) || s.range_m() < 0.0) return Invalid{"range_m", "not a finite distance"};
  if (s.sent_ns() > s.header().stamp_ns()) return Invalid{"sent_ns", "after its reception"};
  return std::nullopt;
}

}  // namespace devre
