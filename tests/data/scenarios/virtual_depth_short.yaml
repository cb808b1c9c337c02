# Experiment 1 shortened for CI: 1 m, then 3 m, then 4 m, 50 s each (the settling bound derived in
# tests/control/lowlevel_control_test.cc is 40 s, so each depth is then held for 10 s).
name: virtual_depth_short
seed: 2001
mode: virtual
duration_s: 150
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
      - {at_s: 50, depth_m: 3}
      - {at_s: 100, depth_m: 4}
  depth_log: {}
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {rate_hz: 10}
actuators:
  thrusters: {}
