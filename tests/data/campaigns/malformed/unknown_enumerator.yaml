# expect: 6 criteria.calm.at_most
name: unknown_enumerator
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
criteria:
  calm: {topic: safety/status, field: level, take: max, at_most: SAFETY_FINE}
