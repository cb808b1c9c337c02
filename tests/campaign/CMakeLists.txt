# The campaign core without a bus (draws, criteria, summaries), and `devre batch` with real runs.
devre_add_test(campaign_core_test SOURCES campaign_core_test.cc LIBS devre_campaign)
# batch_test's runs take the domains 60 and 61 (--domain 60, two job slots).
devre_add_test(batch_test DOMAIN 60 TIMEOUT 300 SOURCES batch_test.cc LIBS devre_campaign_core devre_test_support)
set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} 61 CACHE INTERNAL "")
# A real one-node Slurm started by the test (as root); its tasks take the domains 62 to 67.
# Skipped, not passed, where Slurm cannot start.
devre_add_test(slurm_test DOMAIN 62 TIMEOUT 400 SOURCES slurm_test.cc LIBS devre_test_support)
set_tests_properties(slurm_test PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} 63 64 65 66 67 CACHE INTERNAL "")
