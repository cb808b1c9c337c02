# Every component kind the devre executable can host, in one library: devre_components, made at
# the end of this file. Each component's node (its DDS side) is compiled there, all of them as one
# unit (devre_component_sources); each component's core stays a library of its own, without DDS
# (tests/runtime/core_split_test.cc). One unit: the nodes share the runtime's readers, writers and
# configuration code, which a unit per component compiled again each time (the 27 node sources:
# 95 s of CPU as 15 units, 41 s as one).

# devre_component_sources(SOURCE... [LINKS LIBRARY...]): a component's node sources (relative to
# the calling directory), the headers beside them and the libraries they build on, for
# devre_components.
function(devre_component_sources)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  foreach(source IN LISTS ARG_UNPARSED_ARGUMENTS)
    get_filename_component(path ${source} ABSOLUTE)
    get_filename_component(dir ${path} DIRECTORY)
    set_property(GLOBAL APPEND PROPERTY DEVRE_COMPONENT_SOURCES ${path})
    set_property(GLOBAL APPEND PROPERTY DEVRE_COMPONENT_INCLUDES ${dir})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY DEVRE_COMPONENT_LINKS ${ARG_LINKS})
endfunction()

# The command line first: a build starts the targets in the order of their directories, and the
# two largest units, devre_components' and the CLI's, are best started first, side by side, with
# the small ones filling in after them.
add_subdirectory(cli)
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

# A fleet's other vehicles as one vehicle's world knows them (the dynamics' and the sonar's), and
# the dynamics engine's component (the core library is components/dynamics).
devre_component_sources(dynamics/node/other_vehicles.cc dynamics/node/dynamics_component.cc
  LINKS devre_dynamics_core devre_world_core)

# Made once every component's directory has named its sources (devre_component_sources).
get_property(sources GLOBAL PROPERTY DEVRE_COMPONENT_SOURCES)
get_property(includes GLOBAL PROPERTY DEVRE_COMPONENT_INCLUDES)
get_property(links GLOBAL PROPERTY DEVRE_COMPONENT_LINKS)
list(REMOVE_DUPLICATES includes)
list(REMOVE_DUPLICATES links)
add_library(devre_components STATIC registry.cc ${sources})
target_include_directories(devre_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${includes})
target_link_libraries(devre_components PUBLIC devre_runtime devre_web ${links} PRIVATE spdlog::spdlog devre_warnings)

