# scenarios/lab_depth.yaml in lockstep, paced at 20x real time, with a 2 s lockstep timeout: for the
# test of a site that dies mid-run (tests/control/experiment1_test.cc).
name: lab_depth_lockstep
description: "experiment 1 over the paper's three sites: onboard computer, simulator, surface console"
seed: 2001
mode: virtual
clock: {mode: lockstep, speed: 20, timeout_s: 2}
duration_s: 160
vehicle: ../../../scenarios/vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
  lowlevel:
    rate_hz: 20
    depth: {kp: 200, ki: 1, kd: 0}     # the paper's PI
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
      - {at_s: 40, depth_m: 3}
      - {at_s: 80, depth_m: 4}
      - {at_s: 120, depth_m: 1}
  depth_log:
    output_dir: out/lab_depth_lockstep

sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {rate_hz: 10}
  bottle: {}

actuators:
  thrusters: {}

deploy:
  sites:
    onboard:
      host: garbi.local
      components: [navigation, lowlevel, setpoints]
    simulator:
      host: simulator.local
      components: [dynamics, thrusters, compass1, compass2, speed1, speed2, depth, bottle]
    console:
      host: console.local
      components: [depth_log]
