# expect: 5 sensors.compass1.source
name: sensors
mode: hybrid
sensors:
  compass1: {}
