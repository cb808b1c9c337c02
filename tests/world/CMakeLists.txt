# World core tests: height map and world files, ray tracers, sonar cone, noise, rendering. No DDS.
add_executable(world_test
  height_map_test.cc
  world_file_test.cc
  ray_tracer_test.cc
  sonar_test.cc
  sonar_noise_test.cc
  render_test.cc
  shipped_worlds_test.cc)
target_link_libraries(world_test PRIVATE devre_world_core GTest::gtest GTest::gtest_main devre_warnings)
target_compile_definitions(world_test PRIVATE
  DEVRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DEVRE_MAKE_WORLDS="$<TARGET_FILE:devre_make_worlds>")
# The shipped-worlds test runs the generator and compares its output with worlds/*.png.
add_dependencies(world_test devre_make_worlds)
add_test(NAME world_test COMMAND world_test)
set_tests_properties(world_test PROPERTIES TIMEOUT 120)

# The world service's components. The mapper's core without DDS; the sonar and mapper as DDS
# participants (domain 17); the devre world command and a virtual_dock run (domain 18).
devre_add_test(occupancy_grid_test SOURCES occupancy_grid_test.cc LIBS devre_world_core)
devre_add_test(world_nodes_test DOMAIN 17 SOURCES sonar_node_test.cc LIBS devre_components devre_test_support)
devre_add_test(world_cli_test DOMAIN 18 SOURCES world_cli_test.cc LIBS devre_world_core devre_test_support)
