# expect: 9 sensors.sonar.beam_width_deg
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    rate_hz: 10
    beam_width_deg: 12
