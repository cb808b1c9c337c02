# The reactive layer of O2CA2 (paper section 5.2). core/: fuzzy rule bases loaded from FLL files
# (fuzzylite) and the cooperative coordinator, no DDS.
add_library(devre_reactive_core STATIC core/rule_base.cc core/coordinator.cc core/behaviors.cc core/wall_tracker.cc core/monitors.cc)
target_include_directories(devre_reactive_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_reactive_core PUBLIC devre_config devre_behaviors PRIVATE PkgConfig::FUZZYLITE devre_warnings)

devre_component_sources(node/reactive_component.cc
  LINKS devre_reactive_core devre_sensors_core)
