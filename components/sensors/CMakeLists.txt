# Virtual state sensors (paper Table 1): compass, water speed, depth (pressure), air bottle.
add_library(devre_sensors STATIC core/sensor_models.cc core/state_sensor_component.cc)
target_include_directories(devre_sensors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_sensors PUBLIC devre_runtime PRIVATE spdlog::spdlog devre_warnings)
