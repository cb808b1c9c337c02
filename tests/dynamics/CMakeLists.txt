# Dynamics core: physics checked against invariants and analytic solutions, no DDS.
# devre_add_test links GTest::gtest_main, sets TIMEOUT 120 and DEVRE_SOURCE_DIR (for garbi.yaml).
devre_add_test(dynamics_test
  SOURCES kinematics_test.cc vehicle_params_test.cc vehicle_model_test.cc allocation_test.cc disturbance_test.cc
    hull_test.cc
  LIBS devre_dynamics_core)

# The dynamics engine and the virtual thrusters as DDS participants, and from the command line.
devre_add_test(dynamics_node_test DOMAIN 19 SOURCES dynamics_node_test.cc LIBS devre_components devre_test_support)
