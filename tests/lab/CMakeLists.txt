# The three-host lab (network namespaces; needs root: without, it exits 77 and ctest says skipped).
devre_add_test(three_host_test DOMAIN 31 TIMEOUT 700 SOURCES three_host_test.cc LIBS devre_runtime devre_test_support)
set_tests_properties(three_host_test PROPERTIES RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# Every component of experiment 2 in its own process, each killed and restarted in turn (real time).
devre_add_test(crash_restart_test DOMAIN 37 TIMEOUT 900 SOURCES crash_restart_test.cc LIBS devre_components devre_test_support)
# Link faults of a lab's sites: on the bus, in a lockstep lab, at run time with the supervisor (real time).
devre_add_test(links_test DOMAIN 38 TIMEOUT 300 SOURCES links_test.cc LIBS devre_runtime devre_test_support)
# Real-time tests with wall-clock bounds take the one devre_realtime lock (tests/CMakeLists.txt):
set_tests_properties(crash_restart_test PROPERTIES RESOURCE_LOCK devre_realtime)
