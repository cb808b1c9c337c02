# expect: 8 sensors.sonar.driver
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    driver:
      port: /dev/ttyUSB3
