# The safety supervisor (docs/SAFETY.md). core/: its rules and levels (safety/supervisor.h, no
# DDS); node/: the safety component.
add_library(devre_safety_core STATIC core/supervisor.cc)
target_include_directories(devre_safety_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_safety_core PUBLIC devre_config devre_navigation_core PRIVATE devre_warnings)  # its unknown variance

devre_component_sources(node/safety_component.cc
  LINKS devre_safety_core devre_dynamics_core)
