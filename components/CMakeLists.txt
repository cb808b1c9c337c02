add_subdirectory(runtime)
add_subdirectory(system)
add_subdirectory(sensors)
foreach(dir dynamics world)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every component kind the devre executable can host.
add_library(devre_components STATIC registry.cc)
target_include_directories(devre_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_components PUBLIC devre_runtime devre_system devre_sensors PRIVATE devre_warnings)

add_subdirectory(cli)
