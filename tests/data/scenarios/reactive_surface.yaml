# Event handler: dive to 3 m, go to (12, 0); once there, surface takes over (tests/control/reactive_test.cc).
name: reactive_surface
seed: 2011
mode: virtual
duration_s: 60
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {}
  navigation: {}
  lowlevel: {}
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      goto: {kind: go_to_point, x_m: 12, y_m: 0, speed_mps: 1.0, radius_m: 1.0}
      surface: {kind: surface, dominant: true, enabled: false}
    on:
      position_reached: {enable: [surface], disable: [depth, goto]}
  track_log:
    output_dir: out/reactive_surface
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
