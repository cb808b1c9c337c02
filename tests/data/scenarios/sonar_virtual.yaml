# The sonar and the mapper alone in the dock world; the test plays the dynamics (sim/state) and
# navigation (nav/state).
name: sonar_virtual
mode: virtual
seed: 17
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
sensors:
  sonar: {rate_hz: 20}
components:
  mapper:
    rate_hz: 20
    publish_rate_hz: 2
    png_period_s: 0
    output_dir: out/sonar_virtual_test
