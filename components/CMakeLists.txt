add_subdirectory(faults)
add_subdirectory(runtime)
add_subdirectory(image)
add_subdirectory(system)
add_subdirectory(sensors)
add_subdirectory(dynamics)
add_subdirectory(actuators)
add_subdirectory(control/navigation)
add_subdirectory(control/lowlevel)
add_subdirectory(control/setpoints)
add_subdirectory(control/reactive)
add_subdirectory(control/execution)
add_subdirectory(safety)
add_subdirectory(experiment)
add_subdirectory(recorder)
add_subdirectory(campaign)
add_subdirectory(security)
add_subdirectory(comms)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/CMakeLists.txt)
  add_subdirectory(world)
endif()

# A fleet's other vehicles as one vehicle's world knows them (the dynamics' and the sonar's).
add_library(devre_other_vehicles STATIC dynamics/node/other_vehicles.cc)
target_include_directories(devre_other_vehicles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/node)
target_link_libraries(devre_other_vehicles PUBLIC devre_runtime devre_dynamics_core PRIVATE devre_warnings)

# The dynamics engine's component (the core library is components/dynamics).
add_library(devre_dynamics STATIC dynamics/node/dynamics_component.cc)
target_include_directories(devre_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/node)
target_link_libraries(devre_dynamics PUBLIC devre_runtime devre_dynamics_core devre_world_core devre_other_vehicles PRIVATE spdlog::spdlog devre_warnings)

# Every component kind the devre executable can host.
add_library(devre_components STATIC registry.cc)
target_include_directories(devre_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_components PUBLIC devre_runtime devre_system devre_sensors devre_dynamics devre_actuators
  devre_navigation devre_lowlevel devre_setpoints devre_reactive devre_execution devre_safety devre_experiment devre_world_nodes devre_recorder devre_web devre_comms PRIVATE devre_warnings)

add_subdirectory(cli)
