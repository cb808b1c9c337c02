# expect: 9 faults[0].device
name: faults_unknown_device
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  compass1: {}
  depth: {}
faults:
  - {device: compas1, kind: stuck, at_s: 60, for_s: 30}
