# bench_console.mjs: the console under load, the dock world with sim/state and nav/state at
# 100 Hz (the issue's "100 Hz state updates"), every sensor, the sonar and the local map.
name: console_100hz
description: the console's render benchmark - state at 100 Hz in the dock world
seed: 2014
mode: virtual
world: ../../worlds/dock.yaml
vehicle: ../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    publish_rate_hz: 100
  navigation:
    rate_hz: 100
  lowlevel:
    rate_hz: 20
  setpoints:
    rate_hz: 5
    heading_deg: 60
    surge_mps: 0.6
    steps: [{at_s: 0, depth_m: 2}]
  mapper:
    resolution_m: 0.5
    size_m: [60, 60]
    png_period_s: 0
    output_dir: out/console_100hz
  console:
    port: 0
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
  bottle: {}
  sonar:
    rate_hz: 10
actuators:
  thrusters: {}
