#include "devre/runtime/topics.h"

namespace devre::topics {

// clang-format off
// The one place where topic names are written.
const Topic<sim::State, sim::StatePubSubType> kSimState{
    {"sim/state", "devre::sim::State", qos::kState,
     "simulator truth: pose, velocity and acceleration (eq. 1-5)"}};
const Topic<sim::AppliedThrusters, sim::AppliedThrustersPubSubType> kSimThrusters{
    {"sim/thrusters", "devre::sim::AppliedThrusters", qos::kState,
     "propeller speeds applied by the virtual actuators"}};
const Topic<sim::Contact, sim::ContactPubSubType> kSimContact{
    {"sim/contact", "devre::sim::Contact", qos::kEvent, "the hull met the world's terrain and was stopped there"}};
const Topic<system::Clock, system::ClockPubSubType> kSimClock{
    {"sim/clock", "devre::system::Clock", qos::kState, "scenario clock"}};
const Topic<sensors::Heading, sensors::HeadingPubSubType> kCompass{
    {"sensors/compass", "devre::sensors::Heading", qos::kSensor, "compass headings (compass1, compass2)"}};
const Topic<sensors::WaterSpeed, sensors::WaterSpeedPubSubType> kWaterSpeed{
    {"sensors/water_speed", "devre::sensors::WaterSpeed", qos::kSensor, "water-speed sensors (speed1, speed2)"}};
const Topic<sensors::Pressure, sensors::PressurePubSubType> kDepthPressure{
    {"sensors/depth", "devre::sensors::Pressure", qos::kSensor, "depth sensor pressure"}};
const Topic<sensors::BottlePressure, sensors::BottlePressurePubSubType> kBottlePressure{
    {"sensors/bottle", "devre::sensors::BottlePressure", qos::kSensor, "air-bottle pressure"}};
const Topic<sensors::SonarRange, sensors::SonarRangePubSubType> kSonar{
    {"sensors/sonar", "devre::sensors::SonarRange", qos::kSensor, "sonar transducer ranges"}};
const Topic<actuators::ThrusterCommand, actuators::ThrusterCommandPubSubType> kThrusterCommand{
    {"actuators/thrusters", "devre::actuators::ThrusterCommand", qos::kSafety,
     "propeller speed set points from the low-level controller"}};
const Topic<nav::NavState, nav::NavStatePubSubType> kNavState{
    {"nav/state", "devre::nav::NavState", qos::kState, "navigation estimate with covariance"}};
const Topic<nav::Calibration, nav::CalibrationPubSubType> kNavCalibration{
    {"nav/calibration", "devre::nav::Calibration", qos::kLatched, "calibration in force"}};
const Topic<control::Setpoint, control::SetpointPubSubType> kSetpoint{
    {"control/setpoint", "devre::control::Setpoint", qos::kCommand,
     "coordinated set point for the low-level controller"}};
const Topic<control::BehaviorCommand, control::BehaviorCommandPubSubType> kBehaviors{
    {"control/behaviors", "devre::control::BehaviorCommand", qos::kLatched,
     "behaviours to turn on or off"}};
const Topic<control::BehaviorStatus, control::BehaviorStatusPubSubType> kBehaviorStatus{
    {"control/behavior_status", "devre::control::BehaviorStatus", qos::kState,
     "activation and output of each behaviour"}};
const Topic<mission::MissionPlan, mission::MissionPlanPubSubType> kMissionPlan{
    {"mission/plan", "devre::mission::MissionPlan", qos::kLatched, "the plan in force"}};
const Topic<mission::MissionStatus, mission::MissionStatusPubSubType> kMissionStatus{
    {"mission/status", "devre::mission::MissionStatus", qos::kLatched, "plan execution status"}};
const Topic<mission::MissionEvent, mission::MissionEventPubSubType> kMissionEvents{
    {"mission/events", "devre::mission::MissionEvent", qos::kEvent, "monitor and timer events"}};
const Topic<mission::MissionRequest, mission::MissionRequestPubSubType> kMissionRequest{
    {"mission/request", "devre::mission::MissionRequest", qos::kCommand, "requests to the planner"}};
const Topic<world::LocalMap, world::LocalMapPubSubType> kLocalMap{
    {"map/local", "devre::world::LocalMap", qos::kState, "local occupancy map from sonar"}};
const Topic<control::Teleop, control::TeleopPubSubType> kTeleop{
    {"hmi/teleop", "devre::control::Teleop", qos::kSafety, "joystick teleoperation"}};
const Topic<nav::Calibration, nav::CalibrationPubSubType> kCalibrationCommand{
    {"hmi/calibration", "devre::nav::Calibration", qos::kCommand, "calibration commands"}};
const Topic<system::SourceSelection, system::SourceSelectionPubSubType> kSources{
    {"system/sources", "devre::system::SourceSelection", qos::kLatched,
     "real / virtual / off selection per sensor and actuator"}};
const Topic<system::Health, system::HealthPubSubType> kHealth{
    {"system/health", "devre::system::Health", qos::kEvent, "component heartbeats"}};
const Topic<system::LockstepAck, system::LockstepAckPubSubType> kLockstep{
    {"system/lockstep", "devre::system::LockstepAck", qos::kEvent,
     "each site's answer to the lockstep clock (tick done, ready, fault)"}};
const Topic<system::RecorderCommand, system::RecorderCommandPubSubType> kRecorderCommand{
    {"system/recorder", "devre::system::RecorderCommand", qos::kLatched, "start or stop a recorder (the logging switch)"}};
const Topic<system::FaultList, system::FaultListPubSubType> kFaults{
    {"system/faults", "devre::system::FaultList", qos::kLatched,
     "the run's faults, scheduled, in force and ended (the scenario's and devre fault's)"}};
const Topic<sensors::Leak, sensors::LeakPubSubType> kLeak{
    {"sensors/leak", "devre::sensors::Leak", qos::kSensor, "water-ingress detector inside the hull"}};
const Topic<safety::SafetyStatus, safety::SafetyStatusPubSubType> kSafetyStatus{
    {"safety/status", "devre::safety::SafetyStatus", qos::kState,
     "the safety supervisor's level and the rules that tripped"}};
const Topic<safety::SafetyRequest, safety::SafetyRequestPubSubType> kSafetyRequest{
    {"safety/request", "devre::safety::SafetyRequest", qos::kCommand, "the operator's reset of the safety supervisor"}};
const Topic<comms::AcousticPacket, comms::AcousticPacketPubSubType> kAcousticTx{
    {"comms/acoustic_tx", "devre::comms::AcousticPacket", qos::kEvent, "a packet handed to an acoustic modem to send"}};
const Topic<comms::AcousticReception, comms::AcousticReceptionPubSubType> kAcousticRx{
    {"comms/acoustic_rx", "devre::comms::AcousticReception", qos::kEvent,
     "a packet an acoustic modem received through the water (delayed, or lost and never here)"}};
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

}  // namespace devre::topics
