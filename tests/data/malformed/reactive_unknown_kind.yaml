# expect: 9 components.reactive.behaviors.wall.kind
name: reactive_unknown_kind
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      wall:
        kind: hover
