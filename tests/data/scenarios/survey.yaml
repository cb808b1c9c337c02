# The deliberative layer end to end (tests/control/experiment2_test.cc): a survey of four free
# waypoints in the dock world's open water, ordered by the planner at the start.
name: survey
seed: 2013
mode: virtual
duration_s: 200
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: missions/survey.yaml
components:
  dynamics: {}
  navigation: {}
  lowlevel: {}
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      goto: {kind: go_to_point, x_m: 0, y_m: 0, enabled: false}
      depth: {kind: keep_depth, depth_m: 0, enabled: false}
      up: {kind: surface, dominant: true, enabled: false}
  execution: {}
  deliberative: {}
  track_log:
    output_dir: out/survey
sensors:
  compass1: {}
  compass2: {}
  speed1: {}
  speed2: {}
  depth: {}
actuators:
  thrusters: {}
