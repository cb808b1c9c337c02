# (included by mission_waypoint_in_pier.yaml): (41, 20) is inside the dock's pier
mission: bad
tasks:
  there: {kind: goto, x_m: 41, y_m: 20, depth_m: 3}
