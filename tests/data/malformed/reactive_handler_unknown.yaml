# expect: 10 components.reactive.on.position_reached.enable[0]
name: reactive_handler_unknown
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      goto: {kind: go_to_point, x_m: 5, y_m: 5}
    on:
      position_reached: {enable: [surfce]}
