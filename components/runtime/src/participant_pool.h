#pragma once
// The participant pool's inside (participant.h has its switch; participant_pool.cc says how).

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <string>

#include "devre/runtime/component_config.h"

namespace devre::participant_pool {

// What makes two participants interchangeable (their name, domain, network and security), or ""
// while the pool is off.
std::string key(int domain_id, const std::string& name, Network network);
// A kept participant of that key, or nullptr.
eprosima::fastdds::dds::DomainParticipant* take(const std::string& key);
// Keeps an emptied participant for the next of its key; false when the pool is off.
bool keep(const std::string& key, eprosima::fastdds::dds::DomainParticipant* participant);

}  // namespace devre::participant_pool
