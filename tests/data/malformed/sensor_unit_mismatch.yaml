# expect: 6 sensors.speed2.error_sigma_deg
name: sensors
mode: virtual
sensors:
  speed2:
    error_sigma_deg: 0.1
