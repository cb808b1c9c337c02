# expect: 11 components.safety.rules.cage.polygon_m
name: safety_cage_two_points
mode: virtual
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: ../../../scenarios/missions/dock.yaml
components:
  execution: {}
  safety:
    rules:
      cage:
        polygon_m: [[0, 0], [10, 0]]
