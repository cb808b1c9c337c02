# Actuators core: the propellers' top speed, slew and stop, no DDS.
devre_add_test(propellers_test SOURCES propellers_test.cc LIBS devre_actuators_core)
