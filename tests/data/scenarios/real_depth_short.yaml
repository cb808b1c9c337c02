# Experiment 1 in real mode against the vehicle emulator, shortened for CI: 1 m, then 3 m, 50 s
# each (the settling bound of tests/control/lowlevel_control_test.cc is 40 s). Every sensor and
# the thrusters are physical devices behind their drivers; `devre emulate` of this file opens
# their ports (relative to the working directory).
name: real_depth_short
seed: 2001
mode: real
duration_s: 100
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {}
  navigation: {rate_hz: 20}
  lowlevel:
    rate_hz: 20
    depth: {kp: 200, ki: 1, kd: 0}
  setpoints:
    heading_deg: 0
    steps:
      - {at_s: 0, depth_m: 1}
      - {at_s: 50, depth_m: 3}
  depth_log: {output_dir: out/real_depth_short}
  recorder: {output: out/real_depth_short/run.mcap, exclude: "^(sim/clock|system/lockstep)$"}
sensors:
  compass1: {driver: {port: out/real_depth_short/tty/compass1, sentence: HDG}}
  compass2: {driver: {port: out/real_depth_short/tty/compass2}}
  speed1: {driver: {port: out/real_depth_short/tty/speed1}}
  speed2: {driver: {port: out/real_depth_short/tty/speed2}}
  depth: {driver: {port: out/real_depth_short/tty/depth}}
  bottle: {driver: {port: out/real_depth_short/tty/bottle}}
actuators:
  thrusters: {driver: {port: out/real_depth_short/tty/thrusters, watchdog_s: 0.3}}
