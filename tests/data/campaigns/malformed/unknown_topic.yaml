# expect: 6 criteria.deep.topic
name: unknown_topic
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
criteria:
  deep: {topic: nav/stat, field: depth_m, take: max, below: 8}
