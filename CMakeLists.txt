cmake_minimum_required(VERSION 3.22)
# RelWithDebInfo with line tables only (-g1): backtraces and profiles name functions, files and
# lines, and the compile takes 25% less than with full debug information (-g; 15.5 s against
# 11.7 s for a node's source file). A debugging session: -DCMAKE_BUILD_TYPE=Debug, or
# -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG" on a new build tree.
# (A cache entry set before project(): the compiler's defaults then leave it alone.)
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags of the RelWithDebInfo build type")
project(devre VERSION 0.1.0 LANGUAGES CXX)

# DEVRE: Distributed Environment for Virtual and/or Real Experiments for underwater robots.
# One build from the root; see README.md for the set-up and docs/ARCHITECTURE.md for the layout.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Unity builds: each library's sources compiled as one translation unit, so the Fast DDS, Eigen,
# CLI11, nlohmann-json and spdlog headers and the inline code and templates they bring are
# compiled once per library rather than once per file: the devre executable from scratch in
# under 3 min instead of 9 on two cores (docs/BENCHMARKS.md, "Build"). One unit, not batches of
# 8: the CLI's 20 sources compile in 31 s as one unit, in 56 s as three. Off with
# -DCMAKE_UNITY_BUILD=OFF.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)

# A static library's sources are compiled as soon as the headers they include exist (the IDL's
# generated code, the version stamp), not after every library it links: the compile is not held
# in a chain of libraries, and both cores stay busy to the end of a build.
set(CMAKE_OPTIMIZE_DEPENDENCIES ON)

option(DEVRE_BUILD_TESTS "Build the test suite" ON)
option(DEVRE_BUILD_BENCHMARKS "Build the benchmarks under tests/bench" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DevreWarnings)
include(DevreIdl)
include(DevreEmbed)
include(DevreVersion)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(DevreOpenCV)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Beast and Asio (header-only): the web bridge
# fuzzylite 6 (Debian's libfuzzylite-dev) ships a pkg-config file only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

# The topic contract: C++ type support generated from idl/*.idl into the build tree.
file(GLOB DEVRE_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
devre_generate_idl(devre_idl ${DEVRE_IDL_FILES})

# The IDL texts and the QoS profiles are embedded in the binaries, so that a deployed `devre`
# needs no source tree: the introspection (echo, recorder) reads the same IDL the build used.
devre_embed_files(devre_embedded
  NAMESPACE devre::embedded
  FILES ${DEVRE_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/idl/qos/profiles.xml)

add_subdirectory(components)
add_subdirectory(bridge)
include(DevreInstall)  # cmake --install and the Debian package (deploy/package.sh)

if(DEVRE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
