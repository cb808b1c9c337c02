# expect: 4 world
name: sonar
mode: virtual
world: ../worlds/no_such_world.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar: {}
