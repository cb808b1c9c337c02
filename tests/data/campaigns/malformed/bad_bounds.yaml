# expect: 6 vary.sensors.depth.error_sigma_m.uniform
name: bad_bounds
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
vary:
  sensors.depth.error_sigma_m: {uniform: [0.1, 0.02]}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
