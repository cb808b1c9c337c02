#include "devre/runtime/topics.h"

#include <cctype>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "actuatorsPubSubTypes.h"
#include "commsPubSubTypes.h"
#include "controlPubSubTypes.h"
#include "missionPubSubTypes.h"
#include "navPubSubTypes.h"
#include "safetyPubSubTypes.h"
#include "sensorsPubSubTypes.h"
#include "simPubSubTypes.h"
#include "systemPubSubTypes.h"
#include "worldPubSubTypes.h"

namespace devre::topics {

namespace {
// One topic for the whole run, never a vehicle's own.
constexpr bool kShared = true;
// The type support of generated type P (Topic::make_type).
template <typename P>
eprosima::fastdds::dds::TopicDataType* make() {
  return new P();
}
}  // namespace

// clang-format off
// The one place where topic names are written.
const Topic<sim::State> kSimState{
    {"sim/state", "devre::sim::State", qos::kState,
     "simulator truth: pose, velocity and acceleration (eq. 1-5)"}, make<sim::StatePubSubType>};
const Topic<sim::AppliedThrusters> kSimThrusters{
    {"sim/thrusters", "devre::sim::AppliedThrusters", qos::kState,
     "propeller speeds applied by the virtual actuators"}, make<sim::AppliedThrustersPubSubType>};
const Topic<sim::Contact> kSimContact{
    {"sim/contact", "devre::sim::Contact", qos::kEvent, "the hull met the world's terrain and was stopped there"}, make<sim::ContactPubSubType>};
const Topic<system::Clock> kSimClock{
    {"sim/clock", "devre::system::Clock", qos::kState, "scenario clock", kShared}, make<system::ClockPubSubType>};
const Topic<sensors::Heading> kCompass{
    {"sensors/compass", "devre::sensors::Heading", qos::kSensor, "compass headings (compass1, compass2)"}, make<sensors::HeadingPubSubType>};
const Topic<sensors::WaterSpeed> kWaterSpeed{
    {"sensors/water_speed", "devre::sensors::WaterSpeed", qos::kSensor, "water-speed sensors (speed1, speed2)"}, make<sensors::WaterSpeedPubSubType>};
const Topic<sensors::Pressure> kDepthPressure{
    {"sensors/depth", "devre::sensors::Pressure", qos::kSensor, "depth sensor pressure"}, make<sensors::PressurePubSubType>};
const Topic<sensors::BottlePressure> kBottlePressure{
    {"sensors/bottle", "devre::sensors::BottlePressure", qos::kSensor, "air-bottle pressure"}, make<sensors::BottlePressurePubSubType>};
const Topic<sensors::SonarRange> kSonar{
    {"sensors/sonar", "devre::sensors::SonarRange", qos::kSensor, "sonar transducer ranges"}, make<sensors::SonarRangePubSubType>};
const Topic<actuators::ThrusterCommand> kThrusterCommand{
    {"actuators/thrusters", "devre::actuators::ThrusterCommand", qos::kSafety,
     "propeller speed set points from the low-level controller"}, make<actuators::ThrusterCommandPubSubType>};
const Topic<nav::NavState> kNavState{
    {"nav/state", "devre::nav::NavState", qos::kState, "navigation estimate with covariance"}, make<nav::NavStatePubSubType>};
const Topic<nav::Calibration> kNavCalibration{
    {"nav/calibration", "devre::nav::Calibration", qos::kLatched, "calibration in force"}, make<nav::CalibrationPubSubType>};
const Topic<control::Setpoint> kSetpoint{
    {"control/setpoint", "devre::control::Setpoint", qos::kCommand,
     "coordinated set point for the low-level controller"}, make<control::SetpointPubSubType>};
const Topic<control::BehaviorCommand> kBehaviors{
    {"control/behaviors", "devre::control::BehaviorCommand", qos::kLatched,
     "behaviours to turn on or off"}, make<control::BehaviorCommandPubSubType>};
const Topic<control::BehaviorStatus> kBehaviorStatus{
    {"control/behavior_status", "devre::control::BehaviorStatus", qos::kState,
     "activation and output of each behaviour"}, make<control::BehaviorStatusPubSubType>};
const Topic<mission::MissionPlan> kMissionPlan{
    {"mission/plan", "devre::mission::MissionPlan", qos::kLatched, "the plan in force"}, make<mission::MissionPlanPubSubType>};
const Topic<mission::MissionStatus> kMissionStatus{
    {"mission/status", "devre::mission::MissionStatus", qos::kLatched, "plan execution status"}, make<mission::MissionStatusPubSubType>};
const Topic<mission::MissionEvent> kMissionEvents{
    {"mission/events", "devre::mission::MissionEvent", qos::kEvent, "monitor and timer events"}, make<mission::MissionEventPubSubType>};
const Topic<mission::MissionRequest> kMissionRequest{
    {"mission/request", "devre::mission::MissionRequest", qos::kCommand, "requests to the planner"}, make<mission::MissionRequestPubSubType>};
const Topic<world::LocalMap> kLocalMap{
    {"map/local", "devre::world::LocalMap", qos::kState, "local occupancy map from sonar"}, make<world::LocalMapPubSubType>};
const Topic<control::Teleop> kTeleop{
    {"hmi/teleop", "devre::control::Teleop", qos::kSafety, "joystick teleoperation"}, make<control::TeleopPubSubType>};
const Topic<nav::Calibration> kCalibrationCommand{
    {"hmi/calibration", "devre::nav::Calibration", qos::kCommand, "calibration commands"}, make<nav::CalibrationPubSubType>};
const Topic<system::SourceSelection> kSources{
    {"system/sources", "devre::system::SourceSelection", qos::kLatched,
     "real / virtual / off selection per sensor and actuator", kShared}, make<system::SourceSelectionPubSubType>};
const Topic<system::Health> kHealth{
    {"system/health", "devre::system::Health", qos::kEvent, "component heartbeats", kShared}, make<system::HealthPubSubType>};
const Topic<system::LockstepAck> kLockstep{
    {"system/lockstep", "devre::system::LockstepAck", qos::kEvent,
     "each site's answer to the lockstep clock (tick done, ready, fault)", kShared}, make<system::LockstepAckPubSubType>};
const Topic<system::RecorderCommand> kRecorderCommand{
    {"system/recorder", "devre::system::RecorderCommand", qos::kLatched, "start or stop a recorder (the logging switch)", kShared}, make<system::RecorderCommandPubSubType>};
const Topic<system::FaultList> kFaults{
    {"system/faults", "devre::system::FaultList", qos::kLatched,
     "the run's faults, scheduled, in force and ended (the scenario's and devre fault's)", kShared}, make<system::FaultListPubSubType>};
const Topic<sensors::Leak> kLeak{
    {"sensors/leak", "devre::sensors::Leak", qos::kSensor, "water-ingress detector inside the hull"}, make<sensors::LeakPubSubType>};
const Topic<safety::SafetyStatus> kSafetyStatus{
    {"safety/status", "devre::safety::SafetyStatus", qos::kState,
     "the safety supervisor's level and the rules that tripped"}, make<safety::SafetyStatusPubSubType>};
const Topic<safety::SafetyRequest> kSafetyRequest{
    {"safety/request", "devre::safety::SafetyRequest", qos::kCommand, "the operator's reset of the safety supervisor"}, make<safety::SafetyRequestPubSubType>};
const Topic<comms::AcousticPacket> kAcousticTx{
    {"comms/acoustic_tx", "devre::comms::AcousticPacket", qos::kEvent, "a packet handed to an acoustic modem to send"}, make<comms::AcousticPacketPubSubType>};
const Topic<comms::AcousticReception> kAcousticRx{
    {"comms/acoustic_rx", "devre::comms::AcousticReception", qos::kEvent,
     "a packet an acoustic modem received through the water (delayed, or lost and never here)"}, make<comms::AcousticReceptionPubSubType>};
// clang-format on

const std::vector<TopicInfo>& all() {
  static const std::vector<TopicInfo> kAll{
      kSimState.info,      kSimThrusters.info,   kSimClock.info,       kCompass.info,
      kWaterSpeed.info,    kDepthPressure.info,  kBottlePressure.info, kSonar.info,
      kThrusterCommand.info, kNavState.info,     kNavCalibration.info, kSetpoint.info,
      kBehaviors.info,     kBehaviorStatus.info, kMissionPlan.info,    kMissionStatus.info,
      kMissionEvents.info, kMissionRequest.info, kLocalMap.info,       kTeleop.info,
      kCalibrationCommand.info, kSources.info,   kHealth.info,         kLockstep.info,
      kSimContact.info,    kRecorderCommand.info, kFaults.info,       kLeak.info,
      kSafetyStatus.info,  kSafetyRequest.info,  kAcousticTx.info,     kAcousticRx.info};
  return kAll;
}

std::vector<std::string> operator_topics() {
  std::vector<std::string> out;
  for (const TopicInfo* t : {&kTeleop.info, &kCalibrationCommand.info, &kBehaviors.info, &kMissionRequest.info,
                             &kSources.info, &kRecorderCommand.info, &kSafetyRequest.info}) {
    out.emplace_back(t->name);
  }
  return out;
}

const TopicInfo* find(std::string_view name) {
  for (const auto& t : all()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

namespace {

// A vehicle's topic names live as long as the process: a TopicInfo holds views of them.
std::string_view intern(std::string name) {
  static std::mutex mutex;
  static std::set<std::string, std::less<>> names;
  std::lock_guard<std::mutex> lock(mutex);
  return *names.insert(std::move(name)).first;
}

}  // namespace

TopicInfo of_vehicle(const TopicInfo& info, std::string_view vehicle) {
  if (vehicle.empty() || info.shared || find(info.name) == nullptr) return info;
  TopicInfo scoped = info;
  scoped.name = intern(std::string(vehicle) + "/" + std::string(info.name));
  return scoped;
}

std::optional<Named> resolve(std::string_view name) {
  if (const TopicInfo* t = find(name)) return Named{*t, "", t};
  const auto slash = name.find('/');
  if (slash == std::string_view::npos || slash == 0) return std::nullopt;
  const std::string_view vehicle = name.substr(0, slash);
  const TopicInfo* t = find(name.substr(slash + 1));
  if (t == nullptr || t->shared || !valid_vehicle_name(vehicle)) return std::nullopt;
  return Named{of_vehicle(*t, vehicle), std::string(vehicle), t};
}

std::string_view declared_name(std::string_view name) {
  const auto named = resolve(name);
  return named ? named->declared->name : name;
}

bool valid_vehicle_name(std::string_view name) {
  if (name.empty() || name.size() > 63) return false;
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_' ||
          c == '-')) {
      return false;
    }
  }
  return true;
}

namespace {

// A vehicle's topic, kept for as long as the process (callers hold pointers to it).
const TopicInfo* keep(const TopicInfo& scoped) {
  static std::mutex mutex;
  static std::map<std::string, TopicInfo, std::less<>> kept;
  std::lock_guard<std::mutex> lock(mutex);
  return &kept.emplace(std::string(scoped.name), scoped).first->second;
}

}  // namespace

const TopicInfo* find_named(std::string_view name) {
  const auto named = resolve(name);
  if (!named) return nullptr;
  return named->vehicle.empty() ? named->declared : keep(named->info);
}

std::vector<const TopicInfo*> of_fleet(const std::vector<std::string>& vehicles) {
  std::vector<const TopicInfo*> out;
  for (const auto& t : all()) out.push_back(&t);
  for (const auto& v : vehicles) {
    for (const auto& t : all()) {
      if (!t.shared) out.push_back(keep(of_vehicle(t, v)));
    }
  }
  return out;
}

}  // namespace devre::topics
