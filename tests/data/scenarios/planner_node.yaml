# The deliberative and execution layers alone (tests/control/planner_node_test.cc plays the
# navigation, the reactive layer's events and the operator).
name: planner_node
world: ../../../worlds/dock.yaml
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: missions/survey.yaml
components:
  execution: {rate_hz: 20}
  deliberative: {rate_hz: 20}
