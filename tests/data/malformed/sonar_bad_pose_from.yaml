# expect: 8 sensors.sonar.pose_from
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    pose_from: gps
