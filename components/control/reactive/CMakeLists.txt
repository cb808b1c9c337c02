# The reactive layer of O2CA2 (paper section 5.2). core/: fuzzy rule bases loaded from FLL files
# (fuzzylite) and the cooperative coordinator, no DDS.
add_library(devre_reactive_core STATIC core/rule_base.cc core/coordinator.cc core/behaviors.cc core/wall_tracker.cc core/monitors.cc)
target_include_directories(devre_reactive_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_reactive_core PUBLIC devre_config devre_behaviors PRIVATE PkgConfig::FUZZYLITE devre_warnings)

add_library(devre_reactive STATIC node/reactive_component.cc)
target_include_directories(devre_reactive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_reactive PUBLIC devre_runtime devre_reactive_core devre_sensors_core PRIVATE spdlog::spdlog devre_warnings)
