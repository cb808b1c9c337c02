# The paper's hybrid experiment (section 6, Fig. 7d): experiment 2's dock mission with the real
# vehicle in the water and a virtual dock. The thrusters, compasses, speed, depth and bottle
# sensors are the physical devices of their driver: sections; the sonar is virtual, its cones
# cast from the navigation estimate (nav/state: the simulator does not know where the real
# vehicle is) against worlds/dock.yaml. The same file as virtual_dock.yaml (Fig. 7c) but for the
# mode and source lines, its name and its output directory. On a desk:
#   devre emulate scenarios/hybrid_dock.yaml &     # GARBI's electronics, out/emulator/*
#   devre run scenarios/hybrid_dock.yaml
# Left in out/hybrid_dock/: fig7d.png (the local map and the trajectory as sensed by the vehicle),
# local_map.png, track.csv, events.csv, behaviors.csv, heading.png, track.png.
name: hybrid_dock
description: paper experiment 2, hybrid mode - the dock mission, mapping the pier with the sonar
seed: 2002
mode: hybrid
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
    output_dir: out/hybrid_dock
  track_log:
    output_dir: out/hybrid_dock
    map_png: fig7d.png

# The driver: sections are the physical devices: here the ports `devre emulate` opens; on the
# vehicle /dev/ttyUSB0 and so on (docs/HARDWARE.md).
sensors:
  compass1: {source: real, driver: {port: out/emulator/compass1, sentence: HDG}}
  compass2: {source: real, driver: {port: out/emulator/compass2, sentence: HDT}}
  speed1: {source: real, driver: {port: out/emulator/speed1}}
  speed2: {source: real, driver: {port: out/emulator/speed2}}
  depth: {source: real, driver: {port: out/emulator/depth}}
  bottle: {source: real, driver: {port: out/emulator/bottle}}
  sonar:
    source: virtual
    rate_hz: 10

actuators:
  thrusters: {source: real, driver: {port: out/emulator/thrusters}}
