# expect: 3 vehicle
name: smoke
vehicle: vehicles/no_such_vehicle.yaml
components:
  clock: {}
