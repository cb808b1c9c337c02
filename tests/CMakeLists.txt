# Test suite. Each test executable is one CTest test and runs its cases one after another; tests
# that open DDS participants get a domain id of their own (DEVRE_TEST_DOMAIN), so `ctest -j2`
# never mixes their traffic.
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

foreach(dir runtime sensors dynamics control world)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(DEVRE_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
