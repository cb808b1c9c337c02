#pragma once
// The topic contract in code: every DEVRE topic is declared here exactly once, with its name,
// its IDL type and its QoS profile (idl/qos/profiles.xml). Code reaches topics through these
// typed handles only; no topic name appears as a string anywhere else (tests/runtime/
// contract_test.cc enforces it).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "actuators.h"
#include "actuatorsPubSubTypes.h"
#include "comms.h"
#include "commsPubSubTypes.h"
#include "control.h"
#include "controlPubSubTypes.h"
#include "mission.h"
#include "missionPubSubTypes.h"
#include "nav.h"
#include "navPubSubTypes.h"
#include "safety.h"
#include "safetyPubSubTypes.h"
#include "sensors.h"
#include "sensorsPubSubTypes.h"
#include "sim.h"
#include "simPubSubTypes.h"
#include "system.h"
#include "systemPubSubTypes.h"
#include "world.h"
#include "worldPubSubTypes.h"

namespace devre {

// QoS profile names, as in idl/qos/profiles.xml.
namespace qos {
inline constexpr std::string_view kSensor = "sensor";
inline constexpr std::string_view kState = "state";
inline constexpr std::string_view kCommand = "command";
inline constexpr std::string_view kEvent = "event";
inline constexpr std::string_view kLatched = "latched";
inline constexpr std::string_view kSafety = "safety";
}  // namespace qos

// Untyped description of a topic, for tools that handle every topic alike (echo, recorder).
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;  // scoped IDL name, e.g. "devre::sensors::Heading"
  std::string_view profile;
  std::string_view summary;    // one line for `devre topics` and the docs
  // One topic for the whole run (the clock, heartbeats, the lockstep, the recorder, faults and
  // sources); every other topic is each vehicle's own in a fleet (of_vehicle).
  bool shared = false;
};

// A typed topic handle.
template <typename T, typename PubSubT>
struct Topic {
  using Type = T;
  using PubSubType = PubSubT;
  TopicInfo info;
};

namespace topics {

// clang-format off
// Simulator (MMVVE)
extern const Topic<sim::State, sim::StatePubSubType>                          kSimState;
extern const Topic<sim::AppliedThrusters, sim::AppliedThrustersPubSubType>    kSimThrusters;
extern const Topic<sim::Contact, sim::ContactPubSubType>                      kSimContact;
extern const Topic<system::Clock, system::ClockPubSubType>                    kSimClock;
// Sensors, real or virtual
extern const Topic<sensors::Heading, sensors::HeadingPubSubType>              kCompass;
extern const Topic<sensors::WaterSpeed, sensors::WaterSpeedPubSubType>        kWaterSpeed;
extern const Topic<sensors::Pressure, sensors::PressurePubSubType>            kDepthPressure;
extern const Topic<sensors::BottlePressure, sensors::BottlePressurePubSubType> kBottlePressure;
extern const Topic<sensors::SonarRange, sensors::SonarRangePubSubType>        kSonar;
// Actuators
extern const Topic<actuators::ThrusterCommand, actuators::ThrusterCommandPubSubType> kThrusterCommand;
// Navigation (sensor subsystem)
extern const Topic<nav::NavState, nav::NavStatePubSubType>                    kNavState;
extern const Topic<nav::Calibration, nav::CalibrationPubSubType>              kNavCalibration;
// Control layers
extern const Topic<control::Setpoint, control::SetpointPubSubType>            kSetpoint;
extern const Topic<control::BehaviorCommand, control::BehaviorCommandPubSubType> kBehaviors;
extern const Topic<control::BehaviorStatus, control::BehaviorStatusPubSubType> kBehaviorStatus;
extern const Topic<mission::MissionPlan, mission::MissionPlanPubSubType>      kMissionPlan;
extern const Topic<mission::MissionStatus, mission::MissionStatusPubSubType>  kMissionStatus;
extern const Topic<mission::MissionEvent, mission::MissionEventPubSubType>    kMissionEvents;
extern const Topic<mission::MissionRequest, mission::MissionRequestPubSubType> kMissionRequest;
// World
extern const Topic<world::LocalMap, world::LocalMapPubSubType>                kLocalMap;
// Operator console (HMI)
extern const Topic<control::Teleop, control::TeleopPubSubType>                kTeleop;
extern const Topic<nav::Calibration, nav::CalibrationPubSubType>              kCalibrationCommand;
// System
extern const Topic<system::SourceSelection, system::SourceSelectionPubSubType> kSources;
extern const Topic<system::Health, system::HealthPubSubType>                  kHealth;
extern const Topic<system::LockstepAck, system::LockstepAckPubSubType>        kLockstep;
extern const Topic<system::RecorderCommand, system::RecorderCommandPubSubType> kRecorderCommand;
extern const Topic<system::FaultList, system::FaultListPubSubType>            kFaults;
extern const Topic<sensors::Leak, sensors::LeakPubSubType>                    kLeak;
extern const Topic<safety::SafetyStatus, safety::SafetyStatusPubSubType>      kSafetyStatus;
extern const Topic<safety::SafetyRequest, safety::SafetyRequestPubSubType>    kSafetyRequest;
// Acoustic communication
extern const Topic<comms::AcousticPacket, comms::AcousticPacketPubSubType>    kAcousticTx;
extern const Topic<comms::AcousticReception, comms::AcousticReceptionPubSubType> kAcousticRx;
// clang-format on

// Every topic above, in declaration order.
const std::vector<TopicInfo>& all();
// The topic of that name, or nullptr.
const TopicInfo* find(std::string_view name);
// A fleet (docs/ARCHITECTURE.md, "A fleet"): each vehicle of a scenario's `vehicles:` has its own
// copy of every topic that is not shared, named "<vehicle>/<topic>" (alpha/nav/state); the type
// and the profile are the declared topic's. A component of a vehicle gets its vehicle's topics
// from its participant without naming them (Participant::set_vehicle); another vehicle's it names
// with of_vehicle.
//
// The topic `info` of `vehicle`; the topic itself when it is shared, `vehicle` is empty or `info`
// is already a vehicle's.
TopicInfo of_vehicle(const TopicInfo& info, std::string_view vehicle);
template <typename T, typename P>
Topic<T, P> of_vehicle(const Topic<T, P>& topic, std::string_view vehicle) {
  return Topic<T, P>{of_vehicle(topic.info, vehicle)};
}
// A name as a user gives it (nav/state, alpha/nav/state): the topic (with that name), its
// vehicle ("" for none) and its declaration; nullopt when it names no topic.
struct Named {
  TopicInfo info;
  std::string vehicle;
  const TopicInfo* declared;
};
std::optional<Named> resolve(std::string_view name);
// The same as a pointer that lives as long as the process: find() for a declared name, else the
// vehicle's topic; nullptr when it names no topic.
const TopicInfo* find_named(std::string_view name);
// The declared topic's name of a vehicle's (alpha/nav/state -> nav/state); else `name`.
std::string_view declared_name(std::string_view name);
// A vehicle's name: 1-63 of a-z 0-9 _ - (a declared name has one slash, a vehicle's two: no vehicle
// name can make one mean the other).
bool valid_vehicle_name(std::string_view name);
// Every topic of a run with these vehicles: all() (the shared ones and those of whatever is in no
// vehicle: the surface station), then each vehicle's own.
std::vector<const TopicInfo*> of_fleet(const std::vector<std::string>& vehicles);
// The operator's commands (the paper's HMI): what the console publishes by default and the
// `operator` identity may write (docs/SECURITY.md).
std::vector<std::string> operator_topics();

}  // namespace topics
}  // namespace devre
