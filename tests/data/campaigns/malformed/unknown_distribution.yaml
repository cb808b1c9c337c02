# expect: 6 vary.sensors.compass1.error_mean_deg.poisson
name: unknown_distribution
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
vary:
  sensors.compass1.error_mean_deg: {poisson: [3]}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
