# The paper's experiment 2 (section 6, Fig. 7c) in virtual mode: from the start (0, 0, 0) the
# vehicle tracks (35, 10, 0), (35, 10, 3), (35, 33, 3), (35, 33, 0) while it circumnavigates the
# dock's pier (x 39..44, y 12..31 in worlds/dock.yaml), its south wall 4 m to port on the leg at
# 3 m, with the sonar mapping it. The plan is scenarios/missions/dock.yaml, run by the execution
# layer; the reactive layer's behaviours carry each task out (go to point, keep depth, follow the
# wall, avoid obstacles, surface). Left in out/virtual_dock/:
#   fig7c.png          the paper's figure: the world's contours, the trajectory as navigated and
#                      as simulated, the waypoints and the local map built from the sonar
#   local_map.png      the mapper's map with the track (every 10 s and at the end)
#   track.csv, events.csv, behaviors.csv, heading.png, track.png
#
#   devre run scenarios/virtual_dock.yaml
name: virtual_dock
description: paper experiment 2, virtual mode - the dock mission, mapping the pier with the sonar
seed: 2002
mode: virtual
duration_s: 110
world: ../worlds/dock.yaml
vehicle: vehicles/garbi.yaml
mission: missions/dock.yaml

components:
  dynamics:
    publish_rate_hz: 50
  navigation:
    rate_hz: 20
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
    output_dir: out/virtual_dock
  track_log:
    output_dir: out/virtual_dock
    map_png: fig7c.png
  safety:                 # the supervisor (docs/SAFETY.md): none of its rules trips on this mission
    rules:
      max_depth: {depth_m: 10, level: abort}
      cage: {polygon_m: [[-15, -15], [-15, 55], [75, 55], [75, -15]], level: abort}
      nav_stale: {after_s: 2, max_depth_sigma_m: 3, level: abort}
      sensor_faulted: {level: warn}
      bottle_low: {min_bar: 20, level: abort}
      leak: {level: abort}
      # real time only: a critical component silent for 3 s stops the vehicle (crash_restart_test)
      component_missing: {components: [navigation, lowlevel, reactive, execution, thrusters], after_s: 3, level: emergency}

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
