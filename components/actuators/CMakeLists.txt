# The virtual actuators (paper section 5.2.2). core/: propeller limits and slew (no DDS);
# node/: the thrusters component.
add_library(devre_actuators_core STATIC core/propellers.cc)
target_include_directories(devre_actuators_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_actuators_core PRIVATE devre_warnings)

devre_component_sources(node/thrusters_component.cc
  LINKS devre_actuators_core devre_dynamics_core devre_faults_core devre_hardware)
