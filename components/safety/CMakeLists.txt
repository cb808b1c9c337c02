# The safety supervisor (docs/SAFETY.md). core/: its rules and levels (safety/supervisor.h, no
# DDS); node/: the safety component.
add_library(devre_safety_core STATIC core/supervisor.cc)
target_include_directories(devre_safety_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_safety_core PUBLIC devre_config devre_navigation_core PRIVATE devre_warnings)  # its unknown variance

add_library(devre_safety STATIC node/safety_component.cc)
target_include_directories(devre_safety PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_safety PUBLIC devre_runtime devre_safety_core devre_dynamics_core PRIVATE spdlog::spdlog devre_warnings)
