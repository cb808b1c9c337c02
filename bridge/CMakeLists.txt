# Bridges between the bus and the world outside it: bridge/hardware/ (drivers for GARBI's
# sensors and thrusters over serial ports and UDP, and the vehicle emulator that stands in for
# them on a desk) and bridge/web/ (the operator console: a Foxglove WebSocket bridge and the
# page it serves).
add_subdirectory(hardware)
add_subdirectory(web)
