# A timed list of depth set points (stands in for the execution layer): node only.
add_library(devre_setpoints STATIC node/setpoints_component.cc)
target_include_directories(devre_setpoints PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_setpoints PUBLIC devre_runtime PRIVATE devre_warnings)
