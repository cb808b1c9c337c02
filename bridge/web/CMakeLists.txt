# The web bridge (the paper's HMI over the network).
# core/: the Foxglove WebSocket protocol (protocol.h) and the HTTP + WebSocket server on
#        Boost.Beast (server.h), no DDS;
# node/: the `console` component: every topic to the clients, the clients' commands to the bus;
# console/: the page it serves (JavaScript, npm packages; bundled by esbuild into the build tree).
# The server's Beast units (server.cc, its sessions, the TCP and TLS layers under them) are
# compiled apart, side by side (core/server_session.h, core/any_stream.h).
add_library(devre_web_core STATIC core/protocol.cc core/server.cc core/server_session.cc core/any_stream.cc core/http_text.cc)
# GCC 12 flags a null dereference inside Asio's scheduler once it is inlined (not in our code).
set_source_files_properties(core/server.cc core/server_session.cc core/any_stream.cc PROPERTIES
  COMPILE_OPTIONS -Wno-null-dereference SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(devre_web_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(OpenSSL REQUIRED COMPONENTS SSL Crypto)
target_link_libraries(devre_web_core PUBLIC Boost::boost Threads::Threads PRIVATE OpenSSL::SSL OpenSSL::Crypto nlohmann_json::nlohmann_json devre_warnings)

# The page is built where an installed devre finds it: share/devre/console beside bin/devre
# (devre/runtime/install.h), in the build tree as under the install prefix.
set(DEVRE_CONSOLE_WWW ${CMAKE_BINARY_DIR}/share/devre/console)
add_library(devre_web STATIC node/console_component.cc)
target_include_directories(devre_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_web PUBLIC devre_runtime devre_web_core devre_world_core
  PRIVATE spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json devre_warnings)

# The page: bundled at every build (esbuild takes well under a second); skipped with a warning
# when the npm packages are not installed (deploy/setup.sh deps installs them).
add_custom_target(devre_console_page ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/console -DOUT=${DEVRE_CONSOLE_WWW}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/console/bundle.cmake
  COMMENT "Bundling the console page into ${DEVRE_CONSOLE_WWW}"
  VERBATIM)
