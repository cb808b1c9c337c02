# World core: height map, world files, ray tracers, sonar cone model and noise, map rendering,
# the mapper's occupancy grid.
# No DDS here; the sonar and mapper nodes build on it.
add_library(devre_world_core STATIC
  core/height_map.cc
  core/world_file.cc
  core/ray_tracer.cc
  core/ray_tracer_avx2.cc
  core/sonar.cc
  core/sonar_noise.cc
  core/render.cc
  core/occupancy_grid.cc)
target_include_directories(devre_world_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_world_core
  PUBLIC devre_config devre_sensors_core devre_image devre::opencv Eigen3::Eigen
  PRIVATE devre_warnings)

# Generates the shipped worlds (worlds/*.png and the YAML beside them are what it writes):
#   devre_make_worlds <output dir>
add_executable(devre_make_worlds tools/make_worlds.cc)
target_link_libraries(devre_make_worlds PRIVATE devre_world_core devre_warnings)

# The world service's components: sonar (the virtual sonar) and mapper (the local map).
devre_component_sources(node/sonar_component.cc node/mapper_component.cc
  LINKS devre_world_core)
