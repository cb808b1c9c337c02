# The control execution layer of O2CA2 (paper section 5.2). core/: missions as data and the plan's
# state machine, no DDS; node/: the execution component.
add_library(devre_execution_core STATIC core/mission.cc core/executor.cc core/planner.cc)
target_include_directories(devre_execution_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_execution_core PUBLIC devre_config devre_behaviors PRIVATE devre_warnings)

devre_component_sources(node/execution_component.cc node/deliberative_component.cc node/plan_idl.cc node/scenario_mission.cc
  LINKS devre_execution_core devre_world_core devre_dynamics_core devre_comms_core)
