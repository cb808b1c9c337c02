# expect: 6 sensors.compass2.driver.sentence
name: driver
mode: real
sensors:
  compass2:
    driver: {port: /dev/ttyUSB1, sentence: GGA}
