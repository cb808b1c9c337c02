# expect: 5 repeats
name: unknown_key
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
repeats: 3
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
