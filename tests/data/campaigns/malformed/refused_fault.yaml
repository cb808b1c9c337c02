# expect: 6 faults[0]
name: refused_fault
scenario: ../../../../scenarios/virtual_depth.yaml
runs: 2
faults:
  - {device: depth, kind: jammed, at_s: 10}
criteria:
  ran_to_end: {run: duration_s, at_least: 1}
