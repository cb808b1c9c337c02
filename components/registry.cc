#include "registry.h"

#include "devre/builtin.h"
#include "devre/runtime/scenario.h"


namespace devre {
namespace {

// The ports of a kind (component_config.h), written with the contract's handles.
template <typename... Topics>
std::vector<std::string> W(const Topics&... t) {
  return {std::string(t.info.name)...};
}
Ports P(std::vector<std::string> writes, std::vector<std::string> reads) { return Ports{std::move(writes), std::move(reads)}; }

using namespace topics;  // NOLINT: the handles, for the table below

// A state sensor: the simulator's state in, its topic out, its source and faults followed.
template <typename Topic>
Ports sensor(const Topic& out) {
  return P(W(out), W(kSimState, kSources, kFaults));
}

}  // namespace

void register_builtin_components(ComponentRegistry& registry) {
  registry.add("acoustic", Role::kModel, "the water between acoustic modems: delay, losses, collisions, half duplex",
               P(W(kAcousticRx), W(kAcousticTx, kSimState)), builtin::acoustic);
  registry.add("clock", Role::kControl, "publishes the scenario clock on sim/clock",
               P(W(kSimClock), {}), builtin::clock);
  registry.add("monitor", Role::kControl, "watches every component's heartbeat and reports",
               P({}, W(kHealth, kSimClock)), builtin::monitor);
  registry.add("dynamics", Role::kModel, "the vehicle's 6-DOF dynamics (eq. 1-5): sim/thrusters -> sim/state",
               P(W(kSimState, kSimContact, kSimClock), W(kSimThrusters, kSources, kSimState)), builtin::dynamics);
  registry.add("thrusters", Role::kActuator, "virtual propellers: actuators/thrusters -> sim/thrusters",
               P(W(kSimThrusters), W(kThrusterCommand, kSafetyStatus, kSources, kFaults)), builtin::thrusters);
  registry.add("navigation", Role::kControl, "logical sensors: compasses, speed, depth -> nav/state",
               P(W(kNavState, kNavCalibration), W(kCompass, kWaterSpeed, kDepthPressure, kThrusterCommand, kCalibrationCommand)), builtin::navigation);
  registry.add("lowlevel", Role::kControl, "PID depth/heading/surge and thrust allocation -> actuators/thrusters",
               P(W(kThrusterCommand), W(kNavState, kSetpoint, kTeleop)), builtin::lowlevel);
  registry.add("setpoints", Role::kControl, "a timed list of depth set points -> control/setpoint",
               P(W(kSetpoint), {}), builtin::setpoints);
  registry.add("reactive", Role::kControl, "behaviours with fuzzy rules, merged by the coordinator -> control/setpoint",
               P(W(kSetpoint, kBehaviorStatus, kMissionEvents), W(kNavState, kSonar, kBottlePressure, kBehaviors, kTeleop)), builtin::reactive);
  registry.add("execution", Role::kControl, "runs the mission's state machine: mission/events -> control/behaviors, mission/status",
               P(W(kBehaviors, kMissionStatus, kMissionEvents, kAcousticTx), W(kMissionPlan, kMissionEvents, kMissionRequest, kNavState, kAcousticRx)), builtin::execution);
  registry.add("deliberative", Role::kControl, "re-plans the mission (free waypoints, added tasks, failures) -> mission/plan",
               P(W(kMissionPlan, kMissionEvents), W(kMissionEvents, kMissionRequest, kMissionStatus, kNavState)), builtin::deliberative);
  registry.add("recorder", Role::kControl, "records topics to an MCAP file (Foxglove, devre info/replay/diff)",
               P({}, {"*"}), builtin::recorder);
  registry.add("replay", Role::kControl, "publishes a recording again, marked replay (also a device's source: replay)",
               P({"*"}, {}), builtin::replay);
  registry.add("depth_log", Role::kControl, "records a depth experiment: CSV and figure at the end",
               P({}, W(kDepthPressure, kNavState, kNavCalibration, kSetpoint)), builtin::depth_log);
  registry.add("track_log", Role::kControl, "records heading and track, navigated and true: CSV and figures at the end",
               P({}, W(kNavState, kSimState, kSetpoint, kBehaviorStatus, kMissionEvents, kLocalMap, kFaults, kSafetyStatus)), builtin::track_log);
  registry.add("fleet_log", Role::kControl, "records a fleet: every vehicle's tracks and local map, the acoustic fixes: CSV and figure",
               P({}, W(kSimState, kNavState, kLocalMap, kSimContact, kAcousticRx)), builtin::fleet_log);
  registry.add("compass", Role::kSensor, "virtual compass: yaw + Table 1 error on sensors/compass",
               sensor(kCompass), builtin::compass);
  registry.add("speed", Role::kSensor, "virtual water-speed sensor with dead zone on sensors/water_speed",
               sensor(kWaterSpeed), builtin::speed);
  registry.add("depth", Role::kSensor, "virtual depth (pressure) sensor on sensors/depth",
               sensor(kDepthPressure), builtin::depth);
  registry.add("bottle", Role::kSensor, "virtual air-bottle pressure sensor on sensors/bottle",
               sensor(kBottlePressure), builtin::bottle);
  registry.add("leak", Role::kSensor, "leak detector: water inside the hull on sensors/leak (the simulated hull is dry)",
               sensor(kLeak), builtin::leak);
  registry.add("sonar", Role::kSensor, "virtual sonar: cones cast against the world -> sensors/sonar",
               P(W(kSonar), W(kSimState, kNavState, kSources)), builtin::sonar);
  registry.add("mapper", Role::kControl, "local occupancy map from sonar and navigation -> map/local, PNG",
               P(W(kLocalMap), W(kNavState, kSonar)), builtin::mapper);
  registry.add("safety", Role::kControl, "the safety supervisor: rules with levels WARN, ABORT, EMERGENCY -> safety/status",
               P(W(kSafetyStatus, kMissionEvents, kMissionRequest), W(kNavState, kSonar, kBottlePressure, kLeak, kHealth, kSafetyRequest)), builtin::safety);
  registry.add("console", Role::kControl, "the operator console: every topic over WebSocket (Foxglove protocol) and the page",
               P(topics::operator_topics(), {"*"}), builtin::console);
  registry.add(kSourcesKind, Role::kControl, "keeps the real / virtual / off selection on system/sources",
               P(W(kSources, kFaults), W(kSources, kFaults)), builtin::sources);
}

const ComponentRegistry& builtin_registry() {
  static const ComponentRegistry kRegistry = [] {
    ComponentRegistry r;
    register_builtin_components(r);
    return r;
  }();
  return kRegistry;
}

}  // namespace devre
