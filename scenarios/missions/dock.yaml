# The paper's experiment 2 (section 6, Fig. 7c) as a plan: from the start (0, 0, 0) to (35, 10) at
# the surface, dive to 3 m, run along the dock's pier with the sonar on it, its south wall 4 m to
# port, as far as (35, 33), and surface there. Each task turns on the reactive layer's behaviours
# of scenarios/virtual_dock.yaml (goto: go_to_point, depth: keep_depth, wall: follow_wall, avoid:
# avoid_obstacle, up: surface) and ends on the event its monitor raises; a deadline fails it.
mission: dock_survey
avoid_distance_m: 2.0
tasks:
  approach:
    kind: goto
    x_m: 35
    y_m: 10
    depth_m: 0
    speed_mps: 1.0
    tolerance_m: 1.5
    timeout_s: 90
  dive:
    kind: dive
    depth_m: 3
    timeout_s: 40
  along_pier:
    kind: circumnavigate
    side: port
    standoff_m: 4
    depth_m: 3
    speed_mps: 0.8
    x_m: 35
    y_m: 33
    tolerance_m: 1.5
    timeout_s: 90
  up:
    kind: surface
    timeout_s: 40
