# expect: 4 tasks.first.on.failed
# expect-file: mission_missing_target.mission.yaml
name: mission_missing_target
vehicle: ../../../scenarios/vehicles/garbi.yaml
mission: mission_missing_target.mission.yaml
components:
  execution: {}
