// The topics the console reads and writes (docs/ARCHITECTURE.md, "The topic contract"), in one
// place, with how each sensor topic's value is shown. Types and enumerators come from the schemas
// the bridge advertises; only names are written here.

export const TOPICS = {
  simState: "sim/state",
  clock: "sim/clock",
  simContact: "sim/contact",
  simThrusters: "sim/thrusters",
  compass: "sensors/compass",
  waterSpeed: "sensors/water_speed",
  depth: "sensors/depth",
  bottle: "sensors/bottle",
  sonar: "sensors/sonar",
  thrusters: "actuators/thrusters",
  navState: "nav/state",
  navCalibration: "nav/calibration",
  setpoint: "control/setpoint",
  behaviors: "control/behaviors",
  behaviorStatus: "control/behavior_status",
  missionPlan: "mission/plan",
  missionStatus: "mission/status",
  missionEvents: "mission/events",
  missionRequest: "mission/request",
  localMap: "map/local",
  teleop: "hmi/teleop",
  calibration: "hmi/calibration",
  sources: "system/sources",
  health: "system/health",
  recorder: "system/recorder",
  lockstep: "system/lockstep",
  faults: "system/faults",
  leak: "sensors/leak",
  safetyStatus: "safety/status",
  safetyRequest: "safety/request",
};

// Header.source, by enumerator name, as the console shows it.
export function sourceLabel(codec, source) {
  const name = codec ? codec.enumName("Source", source) : String(source);
  return name.replace(/^SOURCE_/, "");
}

// The value a sensor topic's row shows: [text, unit]. Topics not listed show their first
// numeric field.
export const SENSOR_READOUTS = {
  [TOPICS.compass]: (s) => [s.heading_deg.toFixed(1), "deg"],
  [TOPICS.waterSpeed]: (s) => [s.speed_mps.toFixed(2), "m/s"],
  [TOPICS.depth]: (s) => [s.pressure_bar.toFixed(4), "bar"],
  [TOPICS.bottle]: (s) => [s.pressure_bar.toFixed(1), "bar"],
  [TOPICS.leak]: (s) => [s.water ? "WET" : "dry", ""],
  [TOPICS.sonar]: (s, codec) => {
    const status = codec ? codec.enumName("RangeStatus", s.status) : String(s.status);
    if (status === "RANGE_ECHO") return [s.range_m.toFixed(2), "m"];
    return [status === "RANGE_NO_ECHO" ? "no echo" : status === "RANGE_BLANKED" ? "blanked" : status, ""];
  },
};

// The parameters of each behaviour kind with their defaults (components/control/reactive/
// reactive/behaviors.h); null = no default. The scenario's values come first; these let the
// operator set the others.
export const BEHAVIOR_KIND_PARAMS = {
  keep_heading: { heading_deg: null },
  keep_depth: { depth_m: null, tolerance_m: 0.3 },
  go_to_point: { x_m: null, y_m: null, depth_m: null, speed_mps: 1.0, radius_m: 1.0 },
  surface: { tolerance_m: 0.2, floating_depth_m: 0 },
  avoid_obstacle: { distance_m: 3.0 },
  follow_wall: { standoff_m: 3.0, side: 1, speed_mps: 0.8, window_s: 3.0, acquire_m: null },
  teleop: {},
};
// keys of a behaviour's scenario section that are not parameters
export const BEHAVIOR_NON_PARAMS = new Set(["kind", "rules", "priority", "dominant", "enabled"]);
export const COMMON_BEHAVIOR_PARAMS = { timeout_s: 0 };

// header.stamp_ns seconds of a sample, or null.
export const stampS = (s) => (Number.isFinite(s?.header?.stamp_ns) ? s.header.stamp_ns / 1e9 : null);
