# scenarios/lab_depth.yaml with data-triggered steps on the reaction chain (navigation, lowlevel,
# thrusters: `step: data`), shortened to 60 s: in lockstep over three site processes the rounds of
# data-triggered steps within a tick cross the sites, and the result must be the one-process run's,
# byte for byte (tests/control/experiment1_test.cc).
name: lab_depth_data
description: "experiment 1 over three sites, data-triggered"
seed: 2001
mode: virtual
duration_s: 60
vehicle: ../../../scenarios/vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
    step: data
  lowlevel:
    rate_hz: 20
    step: data
    depth: {kp: 200, ki: 1, kd: 0}
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
      - {at_s: 30, depth_m: 3}
  depth_log:
    output_dir: out/lab_depth_data

sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {rate_hz: 10}
  bottle: {}

actuators:
  thrusters: {step: data}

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
