# Virtual state sensors (paper Table 1): compass, water speed, depth (pressure), air bottle.
# core/: the sensor models and Table 1 (no DDS); node/: the sensor components.
add_library(devre_sensors_core STATIC core/sensor_models.cc core/echo_gate.cc)
target_include_directories(devre_sensors_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_sensors_core PUBLIC devre_config devre_dynamics_core PRIVATE devre_warnings)

devre_component_sources(node/state_sensor_component.cc
  LINKS devre_sensors_core devre_dynamics_core devre_faults_core devre_hardware)
