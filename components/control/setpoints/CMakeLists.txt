# A timed list of depth set points (stands in for the execution layer). core/: the schedule and
# its parameters (no DDS); node/: the setpoints component.
add_library(devre_setpoints_core STATIC core/schedule.cc)
target_include_directories(devre_setpoints_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_setpoints_core PUBLIC devre_config PRIVATE devre_warnings)

devre_component_sources(node/setpoints_component.cc
  LINKS devre_setpoints_core devre_dynamics_core)
