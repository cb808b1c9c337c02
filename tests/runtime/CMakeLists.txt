add_library(devre_test_support STATIC ${CMAKE_SOURCE_DIR}/tests/support/process.cc)
target_include_directories(devre_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests/support)

devre_add_test(config_test SOURCES config_test.cc LIBS devre_runtime)
devre_add_test(scenario_test SOURCES scenario_test.cc LIBS devre_components devre_test_support)
devre_add_test(contract_test DOMAIN 13 SOURCES contract_test.cc LIBS devre_runtime devre_test_support)
devre_add_test(bus_test DOMAIN 11 SOURCES bus_test.cc LIBS devre_components devre_test_support)
devre_add_test(cli_test DOMAIN 12 SOURCES cli_test.cc LIBS devre_runtime devre_test_support)
devre_add_test(lockstep_test DOMAIN 21 SOURCES lockstep_test.cc LIBS devre_runtime devre_test_support)
