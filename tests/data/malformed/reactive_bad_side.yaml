# expect: 9 components.reactive.behaviors.wall.side
name: reactive_bad_side
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      wall:
        side: left
        kind: follow_wall
