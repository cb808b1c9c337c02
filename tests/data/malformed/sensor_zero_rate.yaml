# expect: 6 sensors.speed1.rate_hz
name: sensors
mode: virtual
sensors:
  speed1:
    rate_hz: 0
