# Experiment 1's closed loop without its log, in real time, for tests that inject bad samples
# into a running system (tests/runtime/bad_input_test.cc).
name: closed_loop
seed: 7
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {}
  navigation: {}
  lowlevel:
    depth: {kp: 200, ki: 1, kd: 0}
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
