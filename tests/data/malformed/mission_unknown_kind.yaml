# expect: 5 tasks.second.kind
# expect-file: mission_unknown_kind.mission.yaml
name: mission_unknown_kind
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: mission_unknown_kind.mission.yaml
components:
  execution: {}
