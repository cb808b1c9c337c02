# Experiment 1 (as scenarios/virtual_depth.yaml) deployed over the paper's three sites (Fig. 1):
# the onboard computer runs the control architecture, the simulator computer the MMVVE (dynamics,
# virtual sensors and actuators), the surface computer the console side (here the experiment log).
# On one machine (loopback):
#   devre node --scenario scenarios/lab_depth.yaml --site simulator &
#   devre node --scenario scenarios/lab_depth.yaml --site onboard &
#   devre node --scenario scenarios/lab_depth.yaml --site console
# On a lab network, on each machine:  deploy/run-site.sh scenarios/lab_depth.yaml SITE
name: lab_depth
description: "experiment 1 over the paper's three sites: onboard computer, simulator, surface console"
seed: 2001
mode: virtual
duration_s: 160
vehicle: vehicles/garbi.yaml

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
    output_dir: out/lab_depth
  recorder:                            # the surface computer keeps the mission's data (MCAP)
    output: out/lab_depth/lab_depth.mcap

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
      components: [depth_log, recorder]
