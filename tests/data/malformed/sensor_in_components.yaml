# expect: 4 components.compass1
name: sensors
components:
  compass1: {}
