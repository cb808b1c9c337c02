# expect: 8 components.sources.schedule[0].set.sonar2
name: sources_schedule_unknown_device
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  sources:
    schedule:
      - {at_s: 20, set: {sonar2: off}}
sensors:
  depth: {}
