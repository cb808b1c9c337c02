#include "registry.h"

#include "devre/runtime/scenario.h"

#include "thrusters_component.h"
#include "dynamics_component.h"
#include "depth_log_component.h"
#include "reactive_component.h"
#include "deliberative_component.h"
#include "execution_component.h"
#include "track_log_component.h"
#include "lowlevel_component.h"
#include "mapper_component.h"
#include "console_component.h"
#include "navigation_component.h"
#include "state_sensor_component.h"
#include "recorder_component.h"
#include "replay_component.h"
#include "setpoints_component.h"
#include "sonar_component.h"
#include "clock_component.h"
#include "monitor_component.h"
#include "sources_component.h"
#include "safety_component.h"

namespace devre {

void register_builtin_components(ComponentRegistry& registry) {
  registry.add("clock", Role::kControl, "publishes the scenario clock on sim/clock",
               [] { return std::make_unique<ClockComponent>(); });
  registry.add("monitor", Role::kControl, "watches every component's heartbeat and reports",
               [] { return std::make_unique<MonitorComponent>(); });
  registry.add("dynamics", Role::kModel, "the vehicle's 6-DOF dynamics (eq. 1-5): sim/thrusters -> sim/state",
               [] { return std::make_unique<DynamicsComponent>(); });
  registry.add("thrusters", Role::kActuator, "virtual propellers: actuators/thrusters -> sim/thrusters",
               [] { return std::make_unique<ThrustersComponent>(); });
  registry.add("navigation", Role::kControl, "logical sensors: compasses, speed, depth -> nav/state",
               [] { return std::make_unique<NavigationComponent>(); });
  registry.add("lowlevel", Role::kControl, "PID depth/heading/surge and thrust allocation -> actuators/thrusters",
               [] { return std::make_unique<LowLevelComponent>(); });
  registry.add("setpoints", Role::kControl, "a timed list of depth set points -> control/setpoint",
               [] { return std::make_unique<SetpointsComponent>(); });
  registry.add("reactive", Role::kControl, "behaviours with fuzzy rules, merged by the coordinator -> control/setpoint",
               [] { return std::make_unique<ReactiveComponent>(); });
  registry.add("execution", Role::kControl, "runs the mission's state machine: mission/events -> control/behaviors, mission/status",
               [] { return std::make_unique<ExecutionComponent>(); });
  registry.add("deliberative", Role::kControl, "re-plans the mission (free waypoints, added tasks, failures) -> mission/plan",
               [] { return std::make_unique<DeliberativeComponent>(); });
  registry.add("recorder", Role::kControl, "records topics to an MCAP file (Foxglove, devre info/replay/diff)",
               [] { return std::make_unique<RecorderComponent>(); });
  registry.add("replay", Role::kControl, "publishes a recording again, marked replay (also a device's source: replay)",
               [] { return std::make_unique<ReplayComponent>(); });
  registry.add("depth_log", Role::kControl, "records a depth experiment: CSV and figure at the end",
               [] { return std::make_unique<DepthLogComponent>(); });
  registry.add("track_log", Role::kControl, "records heading and track, navigated and true: CSV and figures at the end",
               [] { return std::make_unique<TrackLogComponent>(); });
  using Sensor = StateSensorComponent;
  registry.add("compass", Role::kSensor, "virtual compass: yaw + Table 1 error on sensors/compass",
               [] { return std::make_unique<Sensor>(Sensor::Kind::kCompass); });
  registry.add("speed", Role::kSensor, "virtual water-speed sensor with dead zone on sensors/water_speed",
               [] { return std::make_unique<Sensor>(Sensor::Kind::kSpeed); });
  registry.add("depth", Role::kSensor, "virtual depth (pressure) sensor on sensors/depth",
               [] { return std::make_unique<Sensor>(Sensor::Kind::kDepth); });
  registry.add("bottle", Role::kSensor, "virtual air-bottle pressure sensor on sensors/bottle",
               [] { return std::make_unique<Sensor>(Sensor::Kind::kBottle); });
  registry.add("leak", Role::kSensor, "leak detector: water inside the hull on sensors/leak (the simulated hull is dry)",
               [] { return std::make_unique<Sensor>(Sensor::Kind::kLeak); });
  registry.add("sonar", Role::kSensor, "virtual sonar: cones cast against the world -> sensors/sonar",
               [] { return std::make_unique<SonarComponent>(); });
  registry.add("mapper", Role::kControl, "local occupancy map from sonar and navigation -> map/local, PNG",
               [] { return std::make_unique<MapperComponent>(); });
  registry.add("safety", Role::kControl, "the safety supervisor: rules with levels WARN, ABORT, EMERGENCY -> safety/status",
               [] { return std::make_unique<SafetyComponent>(); });
  registry.add("console", Role::kControl, "the operator console: every topic over WebSocket (Foxglove protocol) and the page",
               [] { return std::make_unique<ConsoleComponent>(); });
  registry.add(kSourcesKind, Role::kControl, "keeps the real / virtual / off selection on system/sources",
               [] { return std::make_unique<SourcesComponent>(); });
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
