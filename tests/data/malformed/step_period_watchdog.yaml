# expect: 5 components.lowlevel.step.watchdog_s
name: step_period_watchdog
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  lowlevel: {step: {on: period, watchdog_s: 0.5}}
