# Navigation (the logical sensors). core/: the filters and dead reckoning (no DDS); node/: the
# navigation component.
add_library(devre_navigation_core STATIC core/filters.cc core/navigator.cc)
target_include_directories(devre_navigation_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_navigation_core PUBLIC Eigen3::Eigen PRIVATE devre_sensors_core devre_warnings)

devre_component_sources(node/navigation_component.cc
  LINKS devre_navigation_core devre_sensors_core devre_dynamics_core)
