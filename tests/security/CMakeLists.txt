# DDS-Security: the keystore tool and secured runs, in real processes (docs/SECURITY.md).
devre_add_test(security_test DOMAIN 42 TIMEOUT 600 SOURCES security_test.cc LIBS devre_runtime devre_security devre_test_support)
