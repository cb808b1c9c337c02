# expect: 6 criteria.deep
name: no_verdict
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
criteria:
  deep: {topic: nav/state, field: depth_m, take: max}
