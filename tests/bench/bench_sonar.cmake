# bench_sonar: rays per second of GridTracer against BruteForceMarcher on a 4096 x 4096 world.
#   bench_sonar --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
# Included from tests/bench/CMakeLists.txt.
find_package(benchmark REQUIRED)
add_executable(bench_sonar ${CMAKE_CURRENT_LIST_DIR}/bench_sonar.cc)
target_link_libraries(bench_sonar PRIVATE devre_world_core benchmark::benchmark devre_warnings)
