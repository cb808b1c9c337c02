# Test campaigns (campaign/): the campaign file, its draws, the criteria over a run's samples and
# the summary in its forms. DDS-free; `devre batch` (components/cli/cmd_batch.cc) runs them.
add_library(devre_campaign_core STATIC core/campaign.cc core/criteria.cc core/summary.cc)
target_include_directories(devre_campaign_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_campaign_core PUBLIC devre_config devre_scenario devre_introspect nlohmann_json::nlohmann_json PRIVATE devre_warnings)

# node/: the registry's topics handed to the core's criteria (links the runtime).
add_library(devre_campaign STATIC node/contract.cc)
target_include_directories(devre_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(devre_campaign PUBLIC devre_campaign_core devre_runtime PRIVATE devre_warnings)
