# expect: 4 sensors.depth.source
name: sensors
sensors:
  depth:
    rate_hz: 5
