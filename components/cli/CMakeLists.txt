# The devre command: one executable, one subcommand per task. The subcommands are a library of
# their own, so that they compile beside the components rather than after them (the executable's
# objects wait for every library it links; a static library's wait only for generated headers).
add_library(devre_cli STATIC app.cc cmd_check.cc cmd_behaviors.cc cmd_run.cc cmd_topics.cc cmd_echo.cc cmd_source.cc cmd_fault.cc cmd_pub.cc cmd_world.cc cmd_record.cc cmd_mcap.cc cmd_emulate.cc cmd_console.cc cmd_batch.cc batch_slurm.cc batch_workers.cc cmd_doctor.cc cmd_latency.cc cmd_security.cc common.cc)
target_link_libraries(devre_cli PUBLIC devre_components devre_campaign devre_security devre_hardware devre_web CLI11::CLI11 spdlog::spdlog PRIVATE devre_warnings)
# The command line's own code parses options and starts things; the work is done in the libraries
# it calls, compiled at -O2. At -O1 its one unit compiles in 27 s instead of 34 (Debug keeps -O0).
target_compile_options(devre_cli PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
add_executable(devre main.cc)
# devre_version is stamped at every build (cmake/DevreVersion.cmake): linked here, by the
# executable, so that no library's compile waits for the stamp.
target_link_libraries(devre PRIVATE devre_cli devre_version devre_warnings)
set_target_properties(devre PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
