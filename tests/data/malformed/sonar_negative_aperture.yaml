# expect: 12 sensors.sonar.transducers[0].aperture_deg
name: sonar
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar:
    transducers:
      - name: port
        mount_G_m: [0.0, -0.35, 0.0]
        axis_G: [0.0, -1.0, 0.0]
        aperture_deg: -15
        max_range_m: 30
