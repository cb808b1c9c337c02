# navigation: logical sensors (Kalman filters, dead reckoning, calibration).
add_library(devre_navigation STATIC core/filters.cc core/navigation_component.cc)
target_include_directories(devre_navigation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_navigation PUBLIC devre_runtime Eigen3::Eigen PRIVATE spdlog::spdlog devre_warnings)
