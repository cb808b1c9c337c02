# expect: 8 faults[0].kind
name: faults_unknown_kind
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  compass1: {}
faults:
  - {device: compass1, kind: frozen, at_s: 60, for_s: 30}
