# expect: 10 components.reactive.on.battery_low
name: reactive_unknown_event
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      up: {kind: surface, dominant: true}
    on:
      battery_low: {enable: [up]}
