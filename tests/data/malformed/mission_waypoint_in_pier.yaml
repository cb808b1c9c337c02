# expect: 4 tasks.there.x_m
# expect-file: mission_waypoint_in_pier.mission.yaml
name: mission_waypoint_in_pier
vehicle: ../../../scenarios/vehicles/garbi.yaml
world: ../../../worlds/dock.yaml
mission: mission_waypoint_in_pier.mission.yaml
components:
  execution: {}
