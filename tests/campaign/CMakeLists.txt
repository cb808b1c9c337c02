# The campaign core without a bus (draws, criteria, summaries), and `devre batch` with real runs.
devre_add_test(campaign_core_test SOURCES campaign_core_test.cc LIBS devre_campaign_core devre_runtime)
# batch_test's runs take the domains 60 and 61 (--domain 60, two job slots).
devre_add_test(batch_test DOMAIN 60 TIMEOUT 300 SOURCES batch_test.cc LIBS devre_campaign_core devre_test_support)
set(DEVRE_TEST_DOMAINS ${DEVRE_TEST_DOMAINS} 61 CACHE INTERNAL "")
