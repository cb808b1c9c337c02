# The web bridge and the console.
#   web_protocol_test  the core (no DDS): the Foxglove protocol's parsing and frames, the server's
#                      HTTP side and its WebSocket bounds, against a real server on a free port
#   bridge_test        Node.js: `devre console` as a process, the npm @foxglove/ws-protocol client,
#                      decoding against the advertised schemas, commands reaching `devre echo`,
#                      bad input (tests/web/bridge_test.mjs)
#   console_test       Node.js + Playwright driving Debian's chromium headless against a running
#                      scenario (tests/web/console_test.mjs)
# The Node tests need `npm ci` in tests/web and bridge/web/console (deploy/setup.sh does it).
devre_add_test(web_protocol_test SOURCES web_protocol_test.cc LIBS devre_web_core)
set_source_files_properties(web_protocol_test.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
target_include_directories(web_protocol_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)  # eventually.h (header only: no DDS)

find_program(DEVRE_NODE_EXECUTABLE node)
if(NOT DEVRE_NODE_EXECUTABLE)
  set(DEVRE_NODE_EXECUTABLE node)
endif()
function(devre_add_node_test name script domain timeout)
  if(domain IN_LIST DEVRE_TEST_DOMAINS)
    message(FATAL_ERROR "test domain ${domain} used twice (${name})")
  endif()
  set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} ${domain} CACHE INTERNAL "")
  add_test(NAME ${name}
    COMMAND ${DEVRE_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script} --devre $<TARGET_FILE:devre> --domain ${domain} ${ARGN}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout})
endfunction()
devre_add_node_test(bridge_test bridge_test.mjs 33 120)
devre_add_node_test(console_test console_test.mjs 32 240 --scenario tests/data/scenarios/console_dock.yaml)
# Real-time tests with wall-clock bounds take the one devre_realtime lock (tests/CMakeLists.txt):
set_tests_properties(console_test PROPERTIES RESOURCE_LOCK devre_realtime)
devre_add_node_test(console_fleet_test console_fleet_test.mjs 71 120)
set_tests_properties(console_fleet_test PROPERTIES RESOURCE_LOCK devre_realtime)
