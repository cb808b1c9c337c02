# The safety supervisor beside the dynamics and the virtual thrusters, no mission layer above
# (safety_node_test, safety_process_test): the probe (or the test) plays navigation, the leak
# detector and the low level. Levels: a leak warns, the depth limit is an emergency.
name: safety_nodes
seed: 1
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {publish_rate_hz: 20}
  safety:
    rules:
      max_depth: {depth_m: 5, level: emergency}
      leak: {level: warn}
actuators:
  thrusters: {}
