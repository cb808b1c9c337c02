# expect: 6 sensors.speed1.driver.sentence
name: driver
mode: real
sensors:
  speed1:
    driver: {port: /dev/ttyUSB1, sentence: HDT}
