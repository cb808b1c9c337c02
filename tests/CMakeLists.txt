# Test suite. Each test executable is one CTest test and runs its cases one after another; tests
# that open DDS participants get a domain id of their own (DEVRE_TEST_DOMAIN), so `ctest -j2`
# never mixes their traffic. The long real-time tests whose figures are bounds on the wall clock
# (real_mode_test, hybrid_test, crash_restart_test, console_test) hold one RESOURCE_LOCK,
# devre_realtime: on two cores, two of them at once starved each other (a sensor swap's gap of
# 195 ms against its 150, a page's teleop stream silent past the deadman timeout); each still
# runs beside the lockstep tests, which do not care how fast they go.
find_package(GTest REQUIRED)

# devre_add_test(NAME DOMAIN id SOURCES ... LIBS ...)
set(DEVRE_TEST_DOMAINS "" CACHE INTERNAL "")
function(devre_add_test name)
  cmake_parse_arguments(ARG "" "DOMAIN;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBS} devre_warnings)
  target_compile_definitions(${name} PRIVATE
    DEVRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DEVRE_BINARY_DIR="${CMAKE_BINARY_DIR}"
    DEVRE_EXECUTABLE="$<TARGET_FILE:devre>")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_DOMAIN)
    if(ARG_DOMAIN IN_LIST DEVRE_TEST_DOMAINS)
      message(FATAL_ERROR "test domain ${ARG_DOMAIN} used twice (${name})")
    endif()
    set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} ${ARG_DOMAIN} CACHE INTERNAL "")
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "DEVRE_TEST_DOMAIN=${ARG_DOMAIN}")
  endif()
endfunction()

foreach(dir runtime image system faults comms safety sensors dynamics actuators control world recorder campaign hardware fuzz lab web package security)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(DEVRE_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# The core/node split: every core library's link closure, for core_split_test (no Fast DDS, no
# runtime in any of them).
set(DEVRE_CORE_LIBRARIES devre_config devre_scenario devre_behaviors devre_faults_core devre_campaign_core devre_introspect devre_image devre_system_core devre_dynamics_core devre_sensors_core
  devre_actuators_core devre_navigation_core devre_lowlevel_core devre_setpoints_core devre_reactive_core devre_execution_core devre_safety_core devre_comms_core
  devre_experiment_core devre_world_core devre_mcap devre_hardware_core devre_emulator devre_web_core)
function(devre_link_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(TARGET ${t})
      get_target_property(deps ${t} LINK_LIBRARIES)
      get_target_property(ideps ${t} INTERFACE_LINK_LIBRARIES)
      foreach(d IN LISTS deps ideps)
        if(d AND NOT d MATCHES "NOTFOUND$" AND NOT d MATCHES "^\\$<")
          list(APPEND todo ${d})
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()
set(closures "")
foreach(lib IN LISTS DEVRE_CORE_LIBRARIES)
  devre_link_closure(${lib} closure)
  string(APPEND closures "${lib}: ${closure}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/core_link_closure.txt "${closures}")
devre_add_test(core_split_test SOURCES runtime/core_split_test.cc LIBS devre_config)
