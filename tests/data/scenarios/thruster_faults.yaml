# dynamics and virtual thrusters (scenarios/thruster_test.yaml) with faults on the thrusters:
# thruster 1 failed at 1-2 s, thruster 0 degraded to half its speed at 2.5-3.5 s, every thruster
# stuck at 4-5 s (dynamics_node_test).
name: thruster_faults
seed: 1
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  dynamics: {publish_rate_hz: 20}
actuators:
  thrusters: {}
faults:
  - {device: thrusters, kind: failed, thruster: 1, at_s: 1, for_s: 1}
  - {device: thrusters, kind: degraded, thruster: 0, gain: 0.5, at_s: 2.5, until_s: 3.5}
  - {device: thrusters, kind: stuck, at_s: 4, for_s: 1}
