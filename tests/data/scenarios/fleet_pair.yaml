# Two vehicles, each its dynamics and its propellers (fleet_test): the probe commands alpha's
# propellers only and switches alpha's source alone; bravo must notice neither.
name: fleet_pair
seed: 5
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
vehicles:
  alpha:
    start: {position_m: [0, 0, 0], heading_deg: 0}
    components: &stack
      dynamics: {publish_rate_hz: 50}
    actuators: &actuators
      thrusters: {rate_hz: 20}
  bravo:
    start: {position_m: [0, 20, 0], heading_deg: 90}
    components: *stack
    actuators: *actuators
