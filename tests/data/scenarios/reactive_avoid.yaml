# Avoid obstacle against the pier of the dock world (tests/control/reactive_test.cc): put in the
# water at (30, 21.5) at 3 m heading north, the vehicle is sent to (52, 26), behind the pier (x 39..44,
# y 12..31), at 1 m/s and 3 m depth. The obstacle monitor raises EVENT_OBSTACLE at 7 m; its handler
# enables avoid_obstacle (dominant, distance 3 m), which turns the vehicle away and slides it along
# the wall until it clears the pier. The test checks that the true track never comes within 3 m of
# the pier, and the event and the reaction.
name: reactive_avoid
seed: 2011
mode: virtual
duration_s: 90
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    initial_position_m: [30, 21.5, 3]
  navigation:
    initial_position_m: [30, 21.5]
  lowlevel: {}
  reactive:
    rules_dir: ../../../scenarios/rules
    monitors: {obstacle_m: 7}
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      goto: {kind: go_to_point, x_m: 52, y_m: 26, speed_mps: 1.0, radius_m: 1.5}
      avoid: {kind: avoid_obstacle, distance_m: 3, dominant: true, enabled: false}
    on:
      obstacle: {enable: [avoid]}
  track_log:
    output_dir: out/reactive_avoid
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
  sonar: {}
actuators:
  thrusters: {}
