# Configuration files (YAML with file:line:key errors) and regular expressions (pattern.h): no
# DDS, so that every core library can read its section without linking Fast DDS.
add_library(devre_config STATIC src/config.cc src/install.cc src/latency.cc src/pattern.cc)
target_include_directories(devre_config PUBLIC include)
target_link_libraries(devre_config PUBLIC yaml-cpp PRIVATE devre_warnings)

# Scenario files and what they say about each component instance: no DDS either.
# The mission-to-behaviour contract (devre/behaviors.h): DDS-free, below every layer that uses it.
add_library(devre_behaviors STATIC src/behaviors.cc)
target_include_directories(devre_behaviors PUBLIC include)
target_link_libraries(devre_behaviors PUBLIC devre_config PRIVATE devre_warnings)

add_library(devre_scenario STATIC src/scenario.cc src/component_config.cc src/overrides.cc)
target_include_directories(devre_scenario PUBLIC include)
target_link_libraries(devre_scenario PUBLIC devre_config devre_faults_core yaml-cpp PRIVATE devre_warnings)

# Introspection of the topic contract (the IDL parser, the CDR codec, the IDL emitter) over the
# embedded IDL texts: no DDS either, so that the recorder's reader and the tools decode without it.
add_library(devre_introspect STATIC src/idl_parser.cc src/cdr_codec.cc src/idl_emitter.cc src/embedded.cc)
target_include_directories(devre_introspect PUBLIC include)
target_link_libraries(devre_introspect PUBLIC nlohmann_json::nlohmann_json PRIVATE devre_embedded devre_warnings)

add_library(devre_runtime STATIC
  src/bus.cc
  src/reader.cc
  src/writer.cc
  src/participant_ids.cc
  src/participant_pool.cc
  src/lab_network.cc
  src/clock.cc
  src/component.cc
  src/host.cc
  src/host_follower.cc
  src/host_lockstep.cc
  src/links.cc
  src/raw.cc
  src/security.cc
  src/shm.cc
  src/sources.cc
  src/topics.cc
  src/validate.cc)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # the keystore's identities named by their GUID (security.cc)
target_include_directories(devre_runtime PUBLIC include)
target_link_libraries(devre_runtime
  PUBLIC devre_config devre_scenario devre_behaviors devre_introspect devre_idl yaml-cpp nlohmann_json::nlohmann_json fastrtps fastcdr Threads::Threads
  PRIVATE devre_embedded spdlog::spdlog OpenSSL::Crypto devre_warnings)
