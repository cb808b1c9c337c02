#pragma once
// The lab profile's network from the environment (bus.cc's participants; docs/LAB.md).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace devre {

// DEVRE_INTERFACE, DEVRE_PEERS and, with DDS-Security, unicast discovery on this machine's lab
// address (lab_network.cc says why). Throws BusError.
void configure_lab_network(eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace devre
