# The reactive layer's monitors, timers and event handlers (tests/control/reactive_test.cc), in the
# open water of the dock world. The bottle starts at 199.8 bar: diving, the servo-pressurisation
# draws on it (5 x the outside pressure rise: hull 60 l, bottle 12 l), so it falls below the
# 198.5 bar limit at about 2.6 m -> bottle_low: surface takes over from keep_depth. go_to_point
# cannot reach (30, 0) from (10, 0) in its 12 s deadline -> timeout: go_to_point off, keep_heading
# 90 on. At 20 s the sonar is switched off (sources schedule) -> sensor_stale one second later:
# keep_heading off.
name: reactive_monitors
seed: 2012
mode: virtual
duration_s: 30
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    initial_position_m: [10, 0, 0]
  navigation:
    initial_position_m: [10, 0]
  lowlevel: {}
  sources:
    schedule:
      - {at_s: 20, set: {sonar: off}}
  reactive:
    rules_dir: ../../../scenarios/rules
    sonar: {stale_s: 1.0}
    monitors: {bottle_low_bar: 198.5}
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      goto: {kind: go_to_point, x_m: 30, y_m: 0, speed_mps: 1.0, timeout_s: 12}
      turn: {kind: keep_heading, heading_deg: 90, enabled: false}
      up: {kind: surface, dominant: true, enabled: false}
    on:
      bottle_low: {enable: [up], disable: [depth]}
      timeout: {disable: [goto], enable: [turn]}
      sensor_stale: {disable: [turn]}
  track_log:
    output_dir: out/reactive_monitors
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
  bottle: {initial_pressure_bar: 199.8}
  sonar: {}
actuators:
  thrusters: {}
