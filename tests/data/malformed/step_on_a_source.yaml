# expect: 7 components.setpoints.step
name: step_on_a_source
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  setpoints:
    steps: [{at_s: 0, depth_m: 1}]
    step: data
