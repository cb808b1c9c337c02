# Vehicle dynamics core (paper section 3.2.1, eq. 1-5): parameters from the vehicle file, the 6-DOF
# model and its RK4 step. No DDS here; the dynamics node is a thin shell around this library.
add_library(devre_dynamics_core STATIC
  core/disturbance.cc
  core/hull.cc
  core/kinematics.cc
  core/vehicle_model.cc
  core/vehicle_params.cc)
target_include_directories(devre_dynamics_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_dynamics_core PUBLIC devre_config Eigen3::Eigen PRIVATE devre_warnings)
