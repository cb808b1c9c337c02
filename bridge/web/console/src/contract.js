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
  acousticRx: "comms/acoustic_rx",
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

// The behaviour kinds' parameters and their defaults are the contract's (devre/behaviors.h),
// served by the bridge in /api/scenario as `behaviors`: {kinds: {kind: {key: default or null}},
// common: {key: default}, params: {key: {unit, meaning}}}.

// header.stamp_ns seconds of a sample, or null.
export const stampS = (s) => (Number.isFinite(s?.header?.stamp_ns) ? s.header.stamp_ns / 1e9 : null);
