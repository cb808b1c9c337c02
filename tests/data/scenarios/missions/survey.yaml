# Four survey points in open water, listed in a poor order; free: the deliberative layer orders
# them (tests/control/experiment2_test.cc, the planner end to end).
mission: survey
tasks:
  dive: {kind: dive, depth_m: 3}
  w1: {kind: goto, x_m: 25, y_m: 15, depth_m: 3, free: true, timeout_s: 60}
  w2: {kind: goto, x_m: 5, y_m: 3, depth_m: 3, free: true, timeout_s: 60}
  w3: {kind: goto, x_m: 25, y_m: -3, depth_m: 3, free: true, timeout_s: 60}
  w4: {kind: goto, x_m: 8, y_m: 16, depth_m: 3, free: true, timeout_s: 60}
  home: {kind: goto, x_m: 0, y_m: 0, depth_m: 3, timeout_s: 60}
  up: {kind: surface, timeout_s: 30}
