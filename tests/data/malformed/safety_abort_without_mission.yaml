# expect: 8 components.safety.rules.leak.level
name: safety_abort_without_mission
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  safety:
    rules:
      leak: {level: abort}
sensors:
  leak: {}
