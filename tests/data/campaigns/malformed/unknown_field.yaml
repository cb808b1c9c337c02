# expect: 6 criteria.deep.field
name: unknown_field
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
criteria:
  deep: {topic: nav/state, field: depth, take: max, below: 8}
