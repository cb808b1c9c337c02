# expect: 8 components.setpoints.steps[1].depth_m
name: setpoints_below_max_depth
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  setpoints:
    steps:
      - {at_s: 0, depth_m: 1}
      - {at_s: 10, depth_m: 250}   # GARBI is rated to 200 m
