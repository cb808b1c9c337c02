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
#include "comms.h"
#include "control.h"
#include "mission.h"
#include "nav.h"
#include "safety.h"
#include "sensors.h"
#include "sim.h"
#include "system.h"
#include "world.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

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

// Makes the generated type support of a topic's type (a new object the caller owns).
using TypeFactory = eprosima::fastdds::dds::TopicDataType* (*)();

// A typed topic handle. Its type support is made in src/topics.cc, the one unit that compiles the
// generated PubSubTypes (and Fast DDS's TopicDataType): a component sees only the plain types.
template <typename T>
struct Topic {
  using Type = T;
  TopicInfo info;
  TypeFactory make_type = nullptr;
};

namespace topics {

// clang-format off
// Simulator (MMVVE)
extern const Topic<sim::State>                 kSimState;
extern const Topic<sim::AppliedThrusters>      kSimThrusters;
extern const Topic<sim::Contact>               kSimContact;
extern const Topic<system::Clock>              kSimClock;
// Sensors, real or virtual
extern const Topic<sensors::Heading>           kCompass;
extern const Topic<sensors::WaterSpeed>        kWaterSpeed;
extern const Topic<sensors::Pressure>          kDepthPressure;
extern const Topic<sensors::BottlePressure>    kBottlePressure;
extern const Topic<sensors::SonarRange>        kSonar;
// Actuators
extern const Topic<actuators::ThrusterCommand> kThrusterCommand;
// Navigation (sensor subsystem)
extern const Topic<nav::NavState>              kNavState;
extern const Topic<nav::Calibration>           kNavCalibration;
// Control layers
extern const Topic<control::Setpoint>          kSetpoint;
extern const Topic<control::BehaviorCommand>   kBehaviors;
extern const Topic<control::BehaviorStatus>    kBehaviorStatus;
extern const Topic<mission::MissionPlan>       kMissionPlan;
extern const Topic<mission::MissionStatus>     kMissionStatus;
extern const Topic<mission::MissionEvent>      kMissionEvents;
extern const Topic<mission::MissionRequest>    kMissionRequest;
// World
extern const Topic<world::LocalMap>            kLocalMap;
// Operator console (HMI)
extern const Topic<control::Teleop>            kTeleop;
extern const Topic<nav::Calibration>           kCalibrationCommand;
// System
extern const Topic<system::SourceSelection>    kSources;
extern const Topic<system::Health>             kHealth;
extern const Topic<system::LockstepAck>        kLockstep;
extern const Topic<system::RecorderCommand>    kRecorderCommand;
extern const Topic<system::FaultList>          kFaults;
extern const Topic<sensors::Leak>              kLeak;
extern const Topic<safety::SafetyStatus>       kSafetyStatus;
extern const Topic<safety::SafetyRequest>      kSafetyRequest;
// Acoustic communication
extern const Topic<comms::AcousticPacket>      kAcousticTx;
extern const Topic<comms::AcousticReception>   kAcousticRx;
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
template <typename T>
Topic<T> of_vehicle(const Topic<T>& topic, std::string_view vehicle) {
  return Topic<T>{of_vehicle(topic.info, vehicle), topic.make_type};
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
