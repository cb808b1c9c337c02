# expect: 9 faults[1].at_s
name: faults_overlap
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  compass1: {}
faults:
  - {device: compass1, kind: stuck, at_s: 60, for_s: 30}
  - {device: compass1, kind: bias, at_s: 80, for_s: 5, offset: 10}
