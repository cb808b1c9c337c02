# expect: 8 faults[0].kind
name: faults_thruster_kind_on_a_sensor
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  speed1: {}
faults:
  - {device: speed1, kind: degraded, at_s: 5, gain: 0.5}
