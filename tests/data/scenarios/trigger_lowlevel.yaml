# A data-triggered low level alone, on a slow period (1 Hz): the test plays the navigation and
# reads the commands (tests/runtime/trigger_test.cc).
name: trigger_lowlevel
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  lowlevel: {rate_hz: 1, step: data}
