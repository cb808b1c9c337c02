# Experiment records. core/: plotting (no DDS); node/: the depth_log component.
add_library(devre_experiment_core STATIC core/plot.cc)
target_include_directories(devre_experiment_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_experiment_core PUBLIC devre_image devre::opencv PRIVATE devre_warnings)

devre_component_sources(node/depth_log_component.cc node/track_log_component.cc node/fleet_log_component.cc
  LINKS devre_experiment_core devre_sensors_core devre_dynamics_core devre_world_core devre_comms_core)
