# expect: 6 sensors.compass1.error_sigma_deg
name: sensors
mode: virtual
sensors:
  compass1:
    error_sigma_deg: -2.7
