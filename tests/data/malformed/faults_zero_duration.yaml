# expect: 11 faults[0].for_s
name: faults_zero_duration
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  depth: {}
faults:
  - device: depth
    kind: off
    at_s: 120
    for_s: 0
