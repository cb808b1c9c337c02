# System core: the monitor's heartbeat table, no DDS.
devre_add_test(heartbeat_table_test SOURCES heartbeat_table_test.cc LIBS devre_system_core)
