# expect: 8 components.safety.rules.max_dept
name: safety_unknown_rule
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  safety:
    rules:
      max_dept: {depth_m: 10, level: emergency}
