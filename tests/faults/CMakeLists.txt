devre_add_test(faults_test SOURCES faults_test.cc LIBS devre_faults_core)
