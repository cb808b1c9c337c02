// Fast DDS 2.9 numbers a process's participants 0, 1, 2, ... and never gives a freed number again
// (RTPSDomain's counter only grows), while discovery on a machine probes the ports of ids 0..31
// (maxInitialPeersRange): a process that creates more than 32 participants in its life (a test of
// several lockstep runs, a component restarted by its host) got participants that nobody
// discovered. Each participant takes the lowest id this process is not using (its ports; a port
// another process holds, Fast DDS moves past as it always did) and a GUID prefix of its own that
// is never reused, so that no peer can take a new participant for one that has gone.

#include "participant_ids.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>

namespace devre::participant_ids {
namespace {

struct Ids {
  std::mutex mutex;
  std::set<int> used;
  std::map<const void*, int> of;  // participant -> its id
  std::uint32_t next_serial = 0;
  std::uint16_t host = 0;
  Ids() {
    char name[256] = {};
    ::gethostname(name, sizeof name - 1);
    for (const char* c = name; *c != '\0'; ++c) host = static_cast<std::uint16_t>(host * 31 + static_cast<unsigned char>(*c));
  }
};

Ids& ids() {
  static Ids instance;
  return instance;
}

}  // namespace

namespace {
std::atomic<int> peer_range{32};
}  // namespace

void widen(int participants) {
  const int wanted = (participants + 31) / 32 * 32;
  int now = peer_range.load();
  while (wanted > now && !peer_range.compare_exchange_weak(now, wanted)) {
  }
}

int range() { return peer_range.load(); }

void probe_range(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const auto wanted = static_cast<std::uint32_t>(range());
  for (auto& t : qos.transport().user_transports) {
    auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t);
    if (udp == nullptr || udp->maxInitialPeersRange >= wanted) continue;
    auto wider = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
    wider->maxInitialPeersRange = wanted;
    t = wider;
  }
}

int take(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  Ids& s = ids();
  std::lock_guard<std::mutex> lock(s.mutex);
  int id = 0;
  while (s.used.count(id) != 0) ++id;
  s.used.insert(id);
  qos.wire_protocol().participant_id = id;
  // vendor (eProsima's, as Fast DDS makes its own prefixes), host, process, serial
  auto& prefix = qos.wire_protocol().prefix;
  const auto pid = static_cast<std::uint32_t>(::getpid());
  const std::uint32_t serial = s.next_serial++;
  prefix.value[0] = 0x01;
  prefix.value[1] = 0x0f;
  prefix.value[2] = static_cast<std::uint8_t>(s.host >> 8);
  prefix.value[3] = static_cast<std::uint8_t>(s.host);
  for (int b = 0; b < 4; ++b) prefix.value[4 + b] = static_cast<std::uint8_t>(pid >> (8 * b));
  for (int b = 0; b < 4; ++b) prefix.value[8 + b] = static_cast<std::uint8_t>(serial >> (8 * b));
  return id;
}

void give(int id) {
  Ids& s = ids();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.used.erase(id);
}

void bind(const void* participant, int id) {
  Ids& s = ids();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.of[participant] = id;
}

void release(const void* participant) {
  Ids& s = ids();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (const auto it = s.of.find(participant); it != s.of.end()) {
    s.used.erase(it->second);
    s.of.erase(it);
  }
}

}  // namespace devre::participant_ids
