# Experiment outputs: figures (OpenCV) and data of a run.
add_library(devre_experiment STATIC core/plot.cc core/depth_log_component.cc)
target_include_directories(devre_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_experiment PUBLIC devre_runtime devre::opencv PRIVATE spdlog::spdlog devre_warnings)
