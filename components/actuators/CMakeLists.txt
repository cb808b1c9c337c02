# Virtual actuators: the propellers, limited in speed and slew rate.
add_library(devre_actuators STATIC core/thrusters_component.cc)
target_include_directories(devre_actuators PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_actuators PUBLIC devre_runtime devre_dynamics_core PRIVATE spdlog::spdlog devre_warnings)
