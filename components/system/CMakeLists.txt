# System services. core/: the monitor's heartbeat table (no DDS); node/: the scenario clock, the
# heartbeat monitor and the keeper of system/sources.
add_library(devre_system_core STATIC core/heartbeat_table.cc)
target_include_directories(devre_system_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_system_core PRIVATE devre_warnings)

devre_component_sources(node/clock_component.cc node/monitor_component.cc node/sources_component.cc
  LINKS devre_system_core)
