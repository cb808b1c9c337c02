# The reactive component alone; tests/control/reactive_test.cc plays navigation and the
# execution layer.
name: reactive_node
vehicle: ../../../scenarios/vehicles/garbi.yaml
components:
  reactive:
    rate_hz: 20
    rules_dir: ../../../scenarios/rules
    behaviors:
      heading: {kind: keep_heading, heading_deg: 90}
      goto: {kind: go_to_point, x_m: 100, y_m: 0, enabled: false}
      joystick: {kind: teleop, dominant: true}
