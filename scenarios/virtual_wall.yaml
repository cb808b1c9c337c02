# Wall following with the reactive layer alone (paper section 5.2, experiment 2's dock): the
# vehicle is put in the water at (35, 6) heading east, 4 m south and 6 m west of the corner of the pier of worlds/dock.yaml
# (x 39..44, y 12..31, piles 2.5 m north of it), dives to 3 m and follows the pier's walls with the
# pier on its port side at a standoff of 3 m, round its corners, anticlockwise seen from above: the
# port sonar sees the wall, the reactive layer fits a line through its echoes and the fuzzy rules
# of scenarios/rules/follow_wall.fll hold the distance. No mission, no set-point list: two
# behaviours (keep_depth and follow_wall) under the cooperative coordinator.
#
#   devre run scenarios/virtual_wall.yaml
#
# leaves the track (navigated against true) in out/virtual_wall/track.png, track.csv and
# heading.png, and the mapper's local map from the sonar in out/virtual_wall/local_map.png.
#
# The behaviours start enabled. With `enabled: false` on both (or in a run where another command
# turned them off), this one command from any machine on the domain turns them on, with the side
# (-1 port, 1 starboard), standoff and speed of your choice:
#
#   devre pub control/behaviors '{"behaviors": [
#       {"name": "depth", "enabled": true, "priority": 1, "parameters": [{"key": "depth_m", "value": 3}]},
#       {"name": "wall", "enabled": true, "priority": 1, "parameters": [{"key": "side", "value": -1},
#        {"key": "standoff_m", "value": 3}, {"key": "speed_mps", "value": 0.8}]}]}'
name: virtual_wall
description: follow the dock's pier at a 3 m standoff with the reactive layer (fuzzy behaviours)
seed: 2003
mode: virtual
duration_s: 150
world: ../worlds/dock.yaml
vehicle: vehicles/garbi.yaml

components:
  dynamics:
    publish_rate_hz: 50
    initial_position_m: [35, 6, 0]
    initial_orientation_deg: [0, 0, 90]
  navigation:
    rate_hz: 20
    initial_position_m: [35, 6]
  lowlevel:
    rate_hz: 20
  reactive:
    rate_hz: 10
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      wall: {kind: follow_wall, side: port, standoff_m: 3, speed_mps: 0.8}
  mapper:
    resolution_m: 0.25
    size_m: [100, 100]
    png_period_s: 30
    output_dir: out/virtual_wall
  track_log:
    output_dir: out/virtual_wall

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
