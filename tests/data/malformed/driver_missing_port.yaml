# expect: 6 sensors.depth.driver.port
name: driver
mode: real
sensors:
  depth:
    driver: {baud: 9600}
