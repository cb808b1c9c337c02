# expect: 5 tasks.down.depth_m
# expect-file: mission_below_max_depth.mission.yaml
name: mission_below_max_depth
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: mission_below_max_depth.mission.yaml
components:
  execution: {}
