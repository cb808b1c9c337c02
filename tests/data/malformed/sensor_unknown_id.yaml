# expect: 5 sensors.sextant1
name: sensors
mode: virtual
sensors:
  sextant1:
    rate_hz: 10
