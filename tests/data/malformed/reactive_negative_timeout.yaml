# expect: 8 components.reactive.behaviors.depth.timeout_s
name: reactive_negative_timeout
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rules_dir: ../../../scenarios/rules
    behaviors:
      depth: {kind: keep_depth, depth_m: 3, timeout_s: -5}
