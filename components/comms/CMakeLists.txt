# Acoustic communication between vehicles and the surface (comms/acoustic_channel.h): the
# channel's model, DDS-free.
add_library(devre_comms_core STATIC core/acoustic_channel.cc core/position_report.cc)
target_include_directories(devre_comms_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devre_comms_core PUBLIC devre_config PRIVATE devre_warnings)

# The acoustic component: the channel on the bus (comms/acoustic_tx in, comms/acoustic_rx out).
devre_component_sources(node/acoustic_component.cc
  LINKS devre_comms_core)
