# Two vehicles face to face in open water of the dock, 6 m apart at 2 m depth (fleet_test): each
# one's sonar sees the other's hull; alpha driven ahead meets bravo's hull and stops there.
name: fleet_hulls
seed: 6
mode: virtual
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
vehicles:
  alpha:
    start: {position_m: [0, 0, 2], heading_deg: 0}
    components: &stack
      dynamics: {publish_rate_hz: 50}
    sensors: &sensors
      sonar: {rate_hz: 10}
    actuators: &actuators
      thrusters: {rate_hz: 20}
  bravo:
    start: {position_m: [6, 0, 2], heading_deg: 180}
    components: *stack
    sensors: *sensors
    actuators: *actuators
