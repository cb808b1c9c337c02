# A vehicle at rest with its depth sensor, its leak detector and the safety supervisor, for the
# real-time tests of `devre fault` and `devre safety` and of a supervisor killed (-9) while the
# propellers turn (safety_process_test). Each test hosts the parts it needs with `devre node`.
name: faults_cli
seed: 3
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {publish_rate_hz: 20}
  safety:
    rules:
      leak: {level: warn}
sensors:
  depth: {rate_hz: 20}
  leak: {rate_hz: 5}
actuators:
  thrusters: {}
