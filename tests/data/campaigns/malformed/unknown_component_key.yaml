# expect: 6 vary.sensors.compass1.error_mean_rad
name: unknown_component_key
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
vary:
  sensors.compass1.error_mean_rad: {normal: [0, 1]}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
