# Experiment 1 of the paper (section 6, Fig. 7a), in real mode: the same file as
# virtual_depth.yaml (Fig. 7b) but for its mode line, its name, its output directory and the
# reaction chain stepping on its data (`step: data`: navigation on each sensor sample, the low
# level on each estimate, the thrusters on each command; `devre latency` measures it). Every
# sensor and the thrusters are the physical devices of their driver: sections; the simulator's
# dynamics idles. On a desk the vehicle emulator stands in for GARBI:
#   devre emulate scenarios/real_depth.yaml &      # opens out/emulator/* (pseudo-terminals)
#   devre run scenarios/real_depth.yaml
# On the vehicle, point each port at its device (/dev/ttyUSB0, ...; docs/HARDWARE.md). The run
# leaves out/real_depth/depth.png (Fig. 7a), depth.csv and experiment1.mcap.
name: real_depth
description: paper experiment 1, real mode - alternate depths 1, 3, 4 m with a PI controller
seed: 2001
mode: real
duration_s: 160
vehicle: vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
    step: data                         # and at least every 0.1 s (two periods) without data
  lowlevel:
    rate_hz: 20
    step: data
    depth: {kp: 200, ki: 1, kd: 0}     # the paper's PI
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
      - {at_s: 40, depth_m: 3}
      - {at_s: 80, depth_m: 4}
      - {at_s: 120, depth_m: 1}
  depth_log:
    output_dir: out/real_depth
  recorder:                            # every topic, as MCAP: devre info / plot / replay / diff
    output: out/real_depth/experiment1.mcap

# The driver: sections are the physical devices, used where a source is real (real_depth.yaml,
# hybrid_dock.yaml): here the ports `devre emulate` opens; on the vehicle /dev/ttyUSB0 and so on.
sensors:
  compass1: {driver: {port: out/emulator/compass1, sentence: HDG}}
  compass2: {driver: {port: out/emulator/compass2, sentence: HDT}}
  speed1: {driver: {port: out/emulator/speed1}}
  speed2: {driver: {port: out/emulator/speed2}}
  depth: {rate_hz: 10, driver: {port: out/emulator/depth}}
  bottle: {driver: {port: out/emulator/bottle}}

actuators:
  thrusters: {step: data, driver: {port: out/emulator/thrusters}}
