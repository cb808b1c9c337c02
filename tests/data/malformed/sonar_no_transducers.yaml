# expect: 8 sensors.sonar.transducers
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    transducers: []
