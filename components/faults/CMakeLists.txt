# Fault injection (faults/faults.h): the scenario's faults: section and the fault layer each
# device puts between its output and its topic. DDS-free.
add_library(devre_faults_core STATIC core/faults.cc)
target_include_directories(devre_faults_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_faults_core PUBLIC devre_config PRIVATE devre_warnings)
