# A criterion no run can meet: a depth error below a micrometre. The campaign exits 1.
name: impossible
scenario: ../../../scenarios/virtual_depth.yaml
runs: 2
seed: 5
duration_s: 30
vary:
  components.recorder.topics: "^control/setpoint$"
criteria:
  exact_depth:
    topic: nav/state
    field: depth_m
    minus: {topic: control/setpoint, field: depth_m}
    settle_s: 10
    take: max_abs
    below: 0.000001
  ran_to_end: {run: duration_s, at_least: 29}
