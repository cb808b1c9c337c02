# Bridges between the bus and the world outside it: bridge/hardware/ (drivers for GARBI's
# sensors and thrusters over serial ports and UDP, and the vehicle emulator that stands in for
# them on a desk).
add_subdirectory(hardware)
