# The reactive layer alone above the low level: keep 3 m and go to (25, 15) at 1 m/s, stopping
# within 1 m (tests/control/reactive_test.cc). No world: the sonar is not needed.
name: reactive_goto
seed: 2010
mode: virtual
duration_s: 70
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {}
  navigation: {}
  lowlevel: {}
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      goto: {kind: go_to_point, x_m: 25, y_m: 15, speed_mps: 1.0, radius_m: 1.0}
  track_log:
    output_dir: out/reactive_goto
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
