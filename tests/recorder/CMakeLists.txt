devre_add_test(mcap_test SOURCES mcap_test.cc LIBS devre_mcap)
devre_add_test(recorder_test DOMAIN 27 TIMEOUT 300 SOURCES recorder_test.cc LIBS devre_mcap devre_runtime devre_test_support)
# The independent reader of the recorder's files is Node.js with npm packages (tests/mcap_js).
find_program(DEVRE_NODE_EXECUTABLE node REQUIRED)
target_compile_definitions(recorder_test PRIVATE DEVRE_NODE="${DEVRE_NODE_EXECUTABLE}")
