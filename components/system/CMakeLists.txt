# System services: the scenario clock and the heartbeat monitor.
add_library(devre_system STATIC clock_component.cc monitor_component.cc heartbeat_table.cc
  sources_component.cc)
target_include_directories(devre_system PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_system PUBLIC devre_runtime PRIVATE spdlog::spdlog devre_warnings)
