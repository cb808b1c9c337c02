# The dock mission of experiment 2 (missions/dock.yaml) with a long hold at 3 m by the pier's end
# before surfacing: time for scenarios/faults_dock.yaml's faults to come while the vehicle is down.
mission: dock_faults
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
  hold:
    kind: hold
    depth_m: 3
    duration_s: 120
  up:
    kind: surface
    timeout_s: 60
