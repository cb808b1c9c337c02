# Link faults of a lab (tests/lab/links_test.cc): experiment 1 over the three sites of
# lab_depth_lockstep.yaml, same seed and components, run in lockstep, with two faults on the
# sites' links: the onboard computer's link delayed 0.5 s from 10 s to 20 s (its view of the
# simulator's sensors and the simulator's view of its commands, both ways), and the surface
# console's link lost from 30 s to 40 s (the depth log there gets nothing in between). Until
# 10 s the run is the fault-free lab_depth_lockstep's, sample by sample.
name: lab_links_lockstep
description: "experiment 1 over three sites with a delayed onboard link and a lost console link"
seed: 2001
mode: virtual
clock: {mode: lockstep, speed: max, timeout_s: 5}
duration_s: 60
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
    output_dir: out/lab_links_lockstep

sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {rate_hz: 10}
  bottle: {}

actuators:
  thrusters: {}

faults:
  - {device: onboard, kind: delayed, delay_s: 0.5, at_s: 10, until_s: 20}
  - {device: console, kind: lost, at_s: 30, for_s: 10}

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
