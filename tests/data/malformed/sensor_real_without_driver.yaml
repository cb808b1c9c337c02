# expect: 6 sensors.compass2.source
name: sensors
mode: virtual
sensors:
  compass2:
    source: real
