# The virtual_dock course without the world: dive to 3 m, turn from north to 45 deg and run at
# 1.2 m/s. tests/control/heading_test.cc measures the straight leg after the turn, then a 90 deg
# heading step at speed (45 -> 135 deg at 60 s) and its settling.
name: heading_leg
seed: 2002
mode: virtual
duration_s: 100
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
  lowlevel:
    rate_hz: 20
  setpoints:
    heading_deg: 45
    surge_mps: 1.2
    steps:
      - {at_s: 0, depth_m: 3}
      - {at_s: 60, depth_m: 3, heading_deg: 135}
  track_log:
    output_dir: out/heading_leg
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
