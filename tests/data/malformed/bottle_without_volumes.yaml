# expect: 5 sensors.bottle.hull_volume_m3
name: sensors
mode: virtual
sensors:
  bottle:
    rate_hz: 1
