devre_add_test(mcap_test SOURCES mcap_test.cc LIBS devre_mcap)
devre_add_test(recorder_test DOMAIN 27 TIMEOUT 300 SOURCES recorder_test.cc LIBS devre_mcap devre_runtime devre_test_support)
# The real-time round trip measures timing to a millisecond: it runs alone (RUN_SERIAL), not
# beside another test's load; the rest of the recorder's tests run in lockstep or measure no time.
set_tests_properties(recorder_test PROPERTIES ENVIRONMENT "DEVRE_TEST_DOMAIN=27;GTEST_FILTER=-*RealTime*")
add_test(NAME recorder_realtime_test COMMAND recorder_test)
set_tests_properties(recorder_realtime_test PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
  ENVIRONMENT "DEVRE_TEST_DOMAIN=28;GTEST_FILTER=*RealTime*"
  # Skipped, not passed, when the machine stalls through most of the replay (tests/support/stall_witness.h).
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} 28 CACHE INTERNAL "")
# The independent reader of the recorder's files is Node.js with npm packages (tests/mcap_js).
# Not REQUIRED: `deploy/setup.sh main` configures without Node.js; `setup.sh test` installs it,
# and without it the reader's test fails naming what is missing.
find_program(DEVRE_NODE_EXECUTABLE node)
if(NOT DEVRE_NODE_EXECUTABLE)
  set(DEVRE_NODE_EXECUTABLE node)
endif()
target_compile_definitions(recorder_test PRIVATE DEVRE_NODE="${DEVRE_NODE_EXECUTABLE}")
