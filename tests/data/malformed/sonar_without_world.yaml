# expect: 2 world
name: sonar
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar: {}
