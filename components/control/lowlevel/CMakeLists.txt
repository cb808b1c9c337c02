# lowlevel: PID depth / heading / surge control and thrust allocation.
add_library(devre_lowlevel STATIC core/controller.cc core/lowlevel_component.cc)
target_include_directories(devre_lowlevel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_lowlevel PUBLIC devre_runtime Eigen3::Eigen devre_dynamics_core
  PRIVATE spdlog::spdlog devre_warnings)
