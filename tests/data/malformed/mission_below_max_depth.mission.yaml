# (included by mission_below_max_depth.yaml): GARBI is rated to 200 m (garbi.yaml: max_depth_m)
mission: too_deep
tasks:
  start: {kind: dive, depth_m: 3}
  down: {kind: dive, depth_m: 1500}
