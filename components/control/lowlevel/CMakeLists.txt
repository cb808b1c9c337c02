# The low-level controller. core/: PID, thrust allocation, the arbiter and the whole control law
# with its parameters (no DDS); node/: the lowlevel component.
add_library(devre_lowlevel_core STATIC core/controller.cc core/low_level.cc)
target_include_directories(devre_lowlevel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_lowlevel_core PUBLIC Eigen3::Eigen devre_config devre_dynamics_core PRIVATE devre_warnings)

devre_component_sources(node/lowlevel_component.cc
  LINKS devre_lowlevel_core)
