#pragma once
// Validated reads: what every reader checks of a sample before a component can see it
// (Reader::take and latest). Per type: every number that any reader uses is finite and in the
// range its unit allows, every enum is one the contract knows. The header's stamp is checked by
// the reader against the scenario clock. A sample that fails is counted in the reading
// component's health (per topic and reason) and never reaches the component.
//
// Checks that need the component's configuration (which sensor ids it knows, how many
// thrusters the vehicle has) stay in the component.

#include <optional>
#include <string>

#include "devre/runtime/topics.h"

namespace devre {

struct Invalid {
  std::string field;  // "heading_deg", "omega_radps[2]"
  std::string why;    // "not finite", "outside [0, 360)"
};

std::optional<Invalid> invalid(const sim::State& s);
std::optional<Invalid> invalid(const sim::AppliedThrusters& s);
std::optional<Invalid> invalid(const sim::Contact& s);
std::optional<Invalid> invalid(const system::Clock& s);
std::optional<Invalid> invalid(const sensors::Heading& s);
std::optional<Invalid> invalid(const sensors::WaterSpeed& s);
std::optional<Invalid> invalid(const sensors::Pressure& s);
std::optional<Invalid> invalid(const sensors::BottlePressure& s);
std::optional<Invalid> invalid(const sensors::SonarRange& s);
std::optional<Invalid> invalid(const actuators::ThrusterCommand& s);
std::optional<Invalid> invalid(const nav::NavState& s);
std::optional<Invalid> invalid(const nav::Calibration& s);
std::optional<Invalid> invalid(const control::Setpoint& s);
std::optional<Invalid> invalid(const control::BehaviorCommand& s);
std::optional<Invalid> invalid(const control::BehaviorStatus& s);
std::optional<Invalid> invalid(const control::Teleop& s);
std::optional<Invalid> invalid(const mission::MissionPlan& s);
std::optional<Invalid> invalid(const mission::MissionStatus& s);
std::optional<Invalid> invalid(const mission::MissionEvent& s);
std::optional<Invalid> invalid(const mission::MissionRequest& s);
std::optional<Invalid> invalid(const world::LocalMap& s);
std::optional<Invalid> invalid(const system::SourceSelection& s);
std::optional<Invalid> invalid(const system::Health& s);
std::optional<Invalid> invalid(const system::LockstepAck& s);
std::optional<Invalid> invalid(const system::RecorderCommand& s);
std::optional<Invalid> invalid(const system::FaultList& s);
std::optional<Invalid> invalid(const safety::SafetyStatus& s);
std::optional<Invalid> invalid(const safety::SafetyRequest& s);
std::optional<Invalid> invalid(const comms::AcousticPacket& s);
std::optional<Invalid> invalid(const comms::AcousticReception& s);
// Samples of no declared type (raw bytes) are not checked here.
template <typename T>
std::optional<Invalid> invalid(const T&) {
  return std::nullopt;
}

}  // namespace devre
