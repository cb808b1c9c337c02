# expect: 6 sensors.compass1.driver.baud
name: driver
mode: real
sensors:
  compass1:
    driver: {port: /dev/ttyUSB0, baud: 4801}
