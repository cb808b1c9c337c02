# devre installed (cmake --install) and packaged (deploy/package.sh): real installs into
# throw-away prefixes and roots, experiment 1 run from them.
devre_add_test(install_test DOMAIN 39 TIMEOUT 600 SOURCES install_test.cc LIBS devre_test_support)
