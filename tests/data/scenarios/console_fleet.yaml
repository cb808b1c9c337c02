# The console with a fleet (tests/web/console_fleet_test.mjs): two vehicles, each its dynamics,
# navigation and state sensors, apart in the dock; the web bridge on a free port. Nothing drives
# the vehicles: they float where they start. Real time: a browser is on the other side.
name: console_fleet
description: the console's fleet bench - two vehicles in the dock, the web bridge
seed: 2014
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
vehicles:
  alpha:
    start: {position_m: [0, 0, 0], heading_deg: 0}
    components: &stack
      dynamics: {publish_rate_hz: 20}
      navigation: {rate_hz: 10}
    sensors: &sensors
      compass1: {}
      compass2: {}
      speed1: {}
      speed2: {}
      depth: {}
    actuators: &actuators
      thrusters: {}
  bravo:
    start: {position_m: [12, 20, 0], heading_deg: 90}
    components: *stack
    sensors: *sensors
    actuators: *actuators
components:
  console:
    port: 0
