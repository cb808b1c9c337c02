# Experiment 1's first depth (1 m) over the paper's three sites, in real time, for the three-host
# test (tests/lab/three_host_test.cc): each site runs in a network namespace of its own, joined
# by veth pairs to a bridge. The console keeps a recording and a monitor (the gap when its link is
# cut shows in the monitor's health); the simulator keeps a recording of its own (what the vehicle
# did while the console was away, and while the onboard computer was dead).
name: lab_depth_netns
description: "experiment 1 at 1 m over three hosts (network namespaces)"
seed: 2001
mode: virtual
duration_s: 70
vehicle: ../../../scenarios/vehicles/garbi.yaml

components:
  dynamics: {publish_rate_hz: 50}
  navigation: {rate_hz: 20}
  lowlevel:
    rate_hz: 20
    depth: {kp: 200, ki: 1, kd: 0}
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
  depth_log: {output_dir: out/lab_netns}
  monitor: {expect: [navigation, lowlevel, dynamics, thrusters], stale_after_s: 3, report_period_s: 0}
  recorder: {output: out/lab_netns/console.mcap, topics: "^(nav/state|system/health)$"}
  vehicle_log:
    kind: recorder
    output: out/lab_netns/simulator.mcap
    topics: "^(nav/state|sim/state|sim/thrusters|actuators/thrusters|system/health)$"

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
      host: 10.213.0.1
      components: [navigation, lowlevel, setpoints]
    simulator:
      host: 10.213.0.2
      components: [dynamics, thrusters, compass1, compass2, speed1, speed2, depth, bottle, vehicle_log]
    console:
      host: 10.213.0.3
      components: [depth_log, monitor, recorder]
