# expect: 8 components.sources.schedule[0].set.depth
name: sources_schedule_bad_mode
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  sources:
    schedule:
      - {at_s: 20, set: {depth: broken}}
sensors:
  depth: {}
