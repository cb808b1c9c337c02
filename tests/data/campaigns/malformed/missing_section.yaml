# expect: 6 vary.sensors.compass9.error_mean_deg
name: missing_section
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
vary:
  sensors.compass9.error_mean_deg: {normal: [0, 1]}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
