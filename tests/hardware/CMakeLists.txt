devre_add_test(nmea_test SOURCES nmea_test.cc LIBS devre_hardware_core devre_test_support)
devre_add_test(real_mode_test DOMAIN 29 TIMEOUT 400 SOURCES real_mode_test.cc
  LIBS devre_components devre_hardware devre_test_support)
devre_add_test(hybrid_test DOMAIN 30 TIMEOUT 300 SOURCES hybrid_test.cc LIBS devre_components devre_image devre_test_support)
devre_add_test(emulator_test SOURCES emulator_test.cc LIBS devre_emulator devre_test_support)
# Real-time tests with wall-clock bounds take the one devre_realtime lock (tests/CMakeLists.txt):
set_tests_properties(real_mode_test hybrid_test PROPERTIES RESOURCE_LOCK devre_realtime)
