# Experiment 2 with faults (docs/SAFETY.md): the dock mission (missions/faults_dock.yaml, the
# dock survey with a hold at 3 m by the pier's end) under the safety supervisor, with faults from
# its faults: section:
#   60 s   compass1 stuck for 30 s: navigation leaves it out after 2 s of the same reading, goes on
#          with compass2 and reports compass1 faulted (the supervisor: sensor_faulted, WARN)
#   120 s  the depth sensor off for 5 s: navigation reports it silent (WARN again); its depth
#          uncertainty grows but stays under the nav_stale limit
#   150 s  water in the hull (the leak detector reads wet): leak, ABORT: the mission aborts to its
#          surface behaviour and the vehicle comes up; the mission's report says why
# Left in out/faults_dock/: faults.png (the track on the world, depth against time with the
# faults shaded, the supervisor's level), faults.csv, faults_dock.mcap (every topic), track.csv,
# events.csv, fig7c-style map.png.
#
#   devre run scenarios/faults_dock.yaml --clock lockstep
name: faults_dock
description: experiment 2 with faults - a stuck compass, a silent depth sensor, a leak that aborts the mission
seed: 2002
mode: virtual
duration_s: 200
world: ../worlds/dock.yaml
vehicle: vehicles/garbi.yaml
mission: missions/faults_dock.yaml

faults:
  - {device: compass1, kind: stuck, at_s: 60, for_s: 30}
  - {device: depth, kind: "off", at_s: 120, for_s: 5}
  - {device: leak, kind: wrong, value: 1, at_s: 150}

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
    frozen_after_s: 2      # the virtual compasses' noise never repeats a reading: 2 s of one is stuck
  lowlevel:
    rate_hz: 20
  reactive:
    rate_hz: 10
    monitors: {obstacle_m: 6}
    behaviors:
      goto: {kind: go_to_point, x_m: 0, y_m: 0, enabled: false}
      depth: {kind: keep_depth, depth_m: 0, enabled: false}
      wall: {kind: follow_wall, side: port, standoff_m: 4, enabled: false}
      avoid: {kind: avoid_obstacle, distance_m: 2.0, dominant: true, enabled: false}
      up: {kind: surface, floating_depth_m: 0.45, dominant: true, enabled: false}   # GARBI floats 0.45 m deep
  execution:
    rate_hz: 10
  mapper:
    resolution_m: 0.25
    size_m: [100, 100]
    png_period_s: 10
    output_dir: out/faults_dock
  track_log:
    output_dir: out/faults_dock
    faults_png: faults.png
  recorder:
    output: out/faults_dock/faults_dock.mcap
  safety:
    rules:
      max_depth: {depth_m: 10, level: abort}
      cage: {polygon_m: [[-15, -15], [-15, 55], [75, 55], [75, -15]], level: abort}
      nav_stale: {after_s: 2, max_depth_sigma_m: 3, level: abort}
      sensor_faulted: {level: warn}
      bottle_low: {min_bar: 20, level: abort}
      leak: {level: abort}

# The driver: sections are the physical devices, used where a source is real (hybrid_dock.yaml):
# here the ports `devre emulate` opens; on the vehicle /dev/ttyUSB0 and so on.
sensors:
  compass1: {driver: {port: out/emulator/compass1, sentence: HDG}}
  compass2: {driver: {port: out/emulator/compass2, sentence: HDT}}
  speed1: {driver: {port: out/emulator/speed1}}
  speed2: {driver: {port: out/emulator/speed2}}
  depth: {driver: {port: out/emulator/depth}}
  bottle: {driver: {port: out/emulator/bottle}}
  leak: {driver: {port: out/emulator/leak}}
  sonar:
    rate_hz: 10
    # The paper's multipath glitches on: one reading in 20 lengthened by N(1, 1) m (the sonar's
    # documented figures, world/sonar_noise.h); the mapper and the reactive layer hold them back
    # (echo_gate, sensors/echo_gate.h).
    noise: {glitch_probability: 0.05, glitch_mean_m: 1.0, glitch_sigma_m: 1.0}

actuators:
  thrusters: {driver: {port: out/emulator/thrusters}}
