#pragma once
// Participant ids, reused (bus.cc's participants; participant_ids.cc says why).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace devre::participant_ids {

// Sets qos's participant id to the lowest this process is not using, and a GUID prefix never used
// before; returns the id, which give() or release() hands back.
int take(eprosima::fastdds::dds::DomainParticipantQos& qos);
void give(int id);
// The machine's participant ids that discovery probes (initial peers, maxInitialPeersRange):
// profiles.xml's 32 unless a run on this machine has more participants (a fleet); widen() makes
// it cover `participants` (rounded up to a multiple of 32), range() is the span in force.
void widen(int participants);
int range();
// Sets qos's loopback UDP transport to probe range() ids (a copy of the profile's descriptor).
void probe_range(eprosima::fastdds::dds::DomainParticipantQos& qos);
// The id a created participant holds, until release(participant).
void bind(const void* participant, int id);
void release(const void* participant);

}  // namespace devre::participant_ids
