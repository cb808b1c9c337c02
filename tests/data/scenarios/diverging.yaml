# The dynamics on an unstable vehicle file: it diverges at once (tests/dynamics/dynamics_node_test.cc).
name: diverging
mode: virtual
vehicle: ../vehicles/unstable.yaml
components:
  dynamics: {publish_rate_hz: 20}
