# expect: 5 components.navigation.step
name: step_unknown
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  navigation: {step: sometimes}
