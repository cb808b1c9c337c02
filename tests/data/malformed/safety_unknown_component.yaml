# expect: 8 components.safety.rules.component_missing.components
name: safety_unknown_component
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  safety:
    rules:
      component_missing: {components: [lowlevl], level: emergency}
