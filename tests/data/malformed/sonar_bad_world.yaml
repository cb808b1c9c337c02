# expect: 4 resolution_m
# expect-file: bad_resolution.yaml
name: sonar
mode: virtual
world: ../worlds/bad_resolution.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar: {}
