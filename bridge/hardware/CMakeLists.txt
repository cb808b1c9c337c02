# The hardware bridge (paper: the physical sensor and actuator objects).
# core/: NMEA 0183 and the thruster frames, the device link (serial port or UDP, reconnecting),
#        the `driver:` section, the vehicle emulator (no DDS);
# node/: the drivers inside the device components (what they decode, their counts in health).
add_library(devre_hardware_core STATIC core/nmea.cc core/link.cc core/driver.cc)
target_include_directories(devre_hardware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_hardware_core PUBLIC devre_config Threads::Threads PRIVATE devre_warnings)

add_library(devre_emulator STATIC core/emulator.cc)
target_link_libraries(devre_emulator PUBLIC devre_hardware_core devre_dynamics_core devre_sensors_core PRIVATE devre_warnings)

add_library(devre_hardware STATIC node/device_driver.cc node/emulator_setup.cc)
target_include_directories(devre_hardware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_hardware PUBLIC devre_runtime devre_hardware_core devre_emulator PRIVATE spdlog::spdlog devre_warnings)
