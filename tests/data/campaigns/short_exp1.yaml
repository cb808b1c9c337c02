# Experiment 1 cut to 45 s, six runs: the campaign tests' own (tests/campaign/batch_test.cc).
name: short_exp1
scenario: ../../../scenarios/virtual_depth.yaml
runs: 6
seed: 11
duration_s: 45
vary:
  components.dynamics.disturbance.force_sd_n.2: {uniform: [0, 30]}
  sensors.compass1.error_mean_deg: {normal: [2.9, 2]}
  sensors.depth.error_sigma_m: [0.02, 0.05, 0.1]
  components.lowlevel.depth.kp: {choice: [150, 200]}
  components.recorder.topics: "^control/setpoint$"
faults:
  # The depth sensor reads pressure: 0.01-0.03 bar is 0.1-0.3 m of depth.
  - {device: depth, kind: bias, offset: {uniform: [0.01, 0.03]}, at_s: {uniform: [20, 30]}, for_s: 5, probability: 0.5}
criteria:
  plateau_error:
    topic: nav/state
    field: depth_m
    minus: {topic: control/setpoint, field: depth_m}
    settle_s: 15
    take: max_abs
    below: 1.5
  safety_calm: {topic: safety/status, field: level, take: max, at_most: WARN}
  ran_to_end: {run: duration_s, at_least: 44}
