# navigation and lowlevel alone; the test plays the sensors, the operator and the thrusters.
name: control_nodes
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  navigation: {rate_hz: 20}
  lowlevel: {rate_hz: 20, teleop_timeout_s: 0.3}
