# Benchmarks: not tests; they print figures (docs/BENCHMARKS.md records them with their command).
find_package(benchmark REQUIRED)

add_executable(bench_dynamics bench_dynamics.cc)
target_link_libraries(bench_dynamics PRIVATE devre_dynamics_core benchmark::benchmark devre_warnings)
target_compile_definitions(bench_dynamics PRIVATE DEVRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_sonar.cmake)

add_executable(bench_reactive bench_reactive.cc)
target_link_libraries(bench_reactive PRIVATE devre_reactive_core benchmark::benchmark devre_warnings)
target_compile_definitions(bench_reactive PRIVATE DEVRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The recorder against a bare subscriber in the same run (docs/BENCHMARKS.md).
add_executable(bench_recorder bench_recorder.cc)
target_link_libraries(bench_recorder PRIVATE devre_runtime devre_mcap devre_warnings)
target_compile_definitions(bench_recorder PRIVATE DEVRE_EXECUTABLE="$<TARGET_FILE:devre>")

# The web bridge (devre console) against a bare DDS subscriber in the same run (docs/BENCHMARKS.md).
add_executable(bench_web_bridge bench_web_bridge.cc)
target_link_libraries(bench_web_bridge PRIVATE devre_runtime Boost::boost nlohmann_json::nlohmann_json devre_warnings)
target_compile_definitions(bench_web_bridge PRIVATE DEVRE_EXECUTABLE="$<TARGET_FILE:devre>")
set_source_files_properties(bench_web_bridge.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

# The reaction chain sensor -> navigation -> lowlevel -> thrusters against a bare Fast DDS chain
# in the same run (docs/BENCHMARKS.md, "Latency").
add_executable(bench_latency bench_latency.cc)
target_link_libraries(bench_latency PRIVATE devre_components benchmark::benchmark devre_warnings)
target_compile_definitions(bench_latency PRIVATE DEVRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 DEVRE_EXECUTABLE="$<TARGET_FILE:devre>")

# What a fleet's naming costs: topic prefix against partition, discovery and matching (docs/ARCHITECTURE.md, "A fleet").
add_executable(bench_fleet_naming bench_fleet_naming.cc)
target_link_libraries(bench_fleet_naming PRIVATE devre_runtime devre_warnings)
