# The virtual vehicle alone: dynamics and the virtual thrusters. Drive it by hand and watch it:
#
#   devre run scenarios/thruster_test.yaml
#   devre pub actuators/thrusters '{"omega_radps": [150, 150, 0, 0]}' --rate 20 --duration 10
#   devre echo sim/state --count 1
name: thruster_test
description: dynamics and virtual thrusters only, commanded from the command line
seed: 1
mode: virtual
vehicle: vehicles/garbi.yaml
components:
  dynamics: {publish_rate_hz: 20}
actuators:
  thrusters: {}
