# expect: 8 components.reactive.behaviors.goto.x_m
name: reactive_missing_param
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      goto: {kind: go_to_point, y_m: 5}
