# expect: 6 vary.sensors.compass1.error_mean_deg.normal
name: bad_normal
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
vary:
  sensors.compass1.error_mean_deg: {normal: [2.9, -1]}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
