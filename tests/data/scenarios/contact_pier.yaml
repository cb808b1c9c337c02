# The vehicle meets the world (tests/control/reactive_test.cc): put in the water 6 m south of the
# dock's pier at 3 m, sent north through it at 1 m/s with no obstacle avoidance: the dynamics stop
# its bow at the pier's south face (x = 39) and report the contact on sim/contact.
name: contact_pier
seed: 2014
mode: virtual
duration_s: 20
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics:
    initial_position_m: [33, 21.5, 3]
  navigation:
    initial_position_m: [33, 21.5]
  lowlevel: {}
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      depth: {kind: keep_depth, depth_m: 3}
      goto: {kind: go_to_point, x_m: 50, y_m: 21.5, speed_mps: 1.0}
  track_log:
    output_dir: out/contact_pier
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
