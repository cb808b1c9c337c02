# A lab of a fleet (tests/lab/three_host_test.cc, FourHosts): two vehicles, each its control on its
# own onboard computer, the simulator (both vehicles' dynamics, propellers and sensors, the water
# between the modems) and the console (the fleet's record) on hosts of their own. Each vehicle
# holds a depth of its own (alpha 2 m, bravo 4 m) and reports its position to the surface.
# In lockstep: the four hosts give the one-process run's truth.csv byte for byte.
name: fleet_lab
description: a fleet over four hosts - two onboard computers, the simulator and the console
seed: 3004
mode: virtual
clock: {mode: lockstep}
duration_s: 40
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
vehicles:
  alpha:
    start: {position_m: [0, 0, 0], heading_deg: 0}
    site: onboard-alpha
    components:
      dynamics: {publish_rate_hz: 50}
      navigation: {rate_hz: 20}
      lowlevel: {rate_hz: 20}
      setpoints: {heading_deg: 0, steps: [{at_s: 0, depth_m: 2}]}
    sensors: &sensors
      compass1: {}
      compass2: {}
      speed1: {}
      speed2: {}
      depth: {rate_hz: 10}
    actuators: &actuators
      thrusters: {}
  bravo:
    start: {position_m: [10, 20, 0], heading_deg: 90}
    site: onboard-bravo
    components:
      dynamics: {publish_rate_hz: 50}
      navigation: {rate_hz: 20}
      lowlevel: {rate_hz: 20}
      setpoints: {heading_deg: 90, steps: [{at_s: 0, depth_m: 4}]}
    sensors: *sensors
    actuators: *actuators
components:
  acoustic:
    modems:
      alpha: {vehicle: alpha}
      bravo: {vehicle: bravo}
      surface: {position_m: [0, -10, 0.5]}
  fleet_log:
    output_dir: out/fleet_lab
deploy:
  sites:
    onboard-alpha:
      host: alpha.local
      components: []
    onboard-bravo:
      host: bravo.local
      components: []
    simulator:
      host: simulator.local
      components: [alpha/dynamics, alpha/thrusters, alpha/compass1, alpha/compass2, alpha/speed1, alpha/speed2, alpha/depth,
                   bravo/dynamics, bravo/thrusters, bravo/compass1, bravo/compass2, bravo/speed1, bravo/speed2, bravo/depth,
                   acoustic]
    console:
      host: console.local
      components: [fleet_log]
