add_library(devre_runtime STATIC
  src/bus.cc
  src/clock.cc
  src/component.cc
  src/config.cc
  src/embedded.cc
  src/host.cc
  src/introspect.cc
  src/raw.cc
  src/scenario.cc
  src/shm.cc
  src/sources.cc
  src/topics.cc
  src/validate.cc)
target_include_directories(devre_runtime PUBLIC include)
target_link_libraries(devre_runtime
  PUBLIC devre_idl yaml-cpp nlohmann_json::nlohmann_json fastrtps fastcdr Threads::Threads
  PRIVATE devre_embedded spdlog::spdlog devre_warnings)
