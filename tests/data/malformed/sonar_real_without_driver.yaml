# expect: 8 sensors.sonar.source
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    source: real
