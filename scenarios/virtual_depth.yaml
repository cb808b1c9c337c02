# Experiment 1 of the paper (section 6, Fig. 7b), in virtual mode: the robot alternates between
# the depths z_d = 1, 3 and 4 m with a PI depth controller (P = 200, I = 1). The run leaves the
# depth sensor's readings before filtering, with the set points, against time:
#   out/virtual_depth/depth.png and out/virtual_depth/depth.csv
# and records every topic in out/virtual_depth/experiment1.mcap (Foxglove Studio opens it).
#
#   devre run scenarios/virtual_depth.yaml
name: virtual_depth
description: paper experiment 1, virtual mode - alternate depths 1, 3, 4 m with a PI controller
seed: 2001
mode: virtual
duration_s: 160
vehicle: vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
    initial_position_m: [0, 0, 0]      # at the surface (a campaign varies the start depth)
    disturbance: {force_sd_n: [0, 0, 0]}   # a calm sea (the campaigns vary it: exp1_robustness.yaml)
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
    output_dir: out/virtual_depth
  recorder:                            # every topic, as MCAP: devre info / plot / replay / diff
    output: out/virtual_depth/experiment1.mcap
  safety:                              # the supervisor (docs/SAFETY.md); with no mission layer to
    rules:                             # abort to, its responses are emergencies (thrusters to zero)
      max_depth: {depth_m: 8, level: emergency}
      nav_stale: {after_s: 2, level: emergency}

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
  thrusters: {driver: {port: out/emulator/thrusters}}
