# expect: 6 vary.sensors.depth.error_sigma_m
name: refused_draw
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 3
vary:
  sensors.depth.error_sigma_m: [0.03, -0.5]
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
