# The reaction chain of the vehicle, for bench_latency (docs/BENCHMARKS.md, "Latency"): a sensor
# sample -> navigation -> low level -> thrusters -> the propellers' applied speeds (sim/thrusters).
# The benchmark is the sensors (its own participant writes compass1 and depth samples, stamped as
# they are written) and the observer of sim/thrusters; everything in between is DEVRE's own.
# `step: data` everywhere on the chain (bench_latency also runs it with `step: period`).
#
# Sites for the three-process case (the lab_depth placement: onboard the control, the simulator
# the propellers and the sensors, the console an observer):
#   bench_latency hosts `simulator`; `devre node --site onboard` and `--site console` run beside it.
name: latency_chain
description: "the reaction chain sensor -> navigation -> lowlevel -> thrusters, data-triggered"
seed: 2001
mode: virtual
vehicle: ../../scenarios/vehicles/garbi.yaml

components:
  navigation: {rate_hz: 20, step: data}
  lowlevel:
    rate_hz: 20
    step: data
    depth: {kp: 200, ki: 1, kd: 0}
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
  monitor: {}

actuators:
  thrusters: {step: data}

deploy:
  sites:
    onboard: {host: localhost, components: [navigation, lowlevel, setpoints]}
    simulator: {host: localhost, components: [thrusters, sources]}
    console: {host: localhost, components: [monitor]}
