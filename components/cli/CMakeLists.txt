# The devre command: one executable, one subcommand per task.
add_executable(devre main.cc cmd_check.cc cmd_behaviors.cc cmd_run.cc cmd_topics.cc cmd_echo.cc cmd_source.cc cmd_fault.cc cmd_pub.cc cmd_world.cc cmd_record.cc cmd_mcap.cc cmd_emulate.cc cmd_console.cc cmd_batch.cc batch_slurm.cc batch_workers.cc cmd_doctor.cc cmd_latency.cc cmd_security.cc common.cc)
target_link_libraries(devre PRIVATE devre_components devre_campaign devre_security devre_hardware devre_web devre_version CLI11::CLI11 spdlog::spdlog devre_warnings)
set_target_properties(devre PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
