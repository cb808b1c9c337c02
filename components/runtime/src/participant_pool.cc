// Participants kept for reuse (participant.h): successive lockstep runs in one process take the
// participants the runs before left, emptied of their endpoints, topics and types, instead of
// creating, discovering and deleting their own (docs/ARCHITECTURE.md, "Successive runs in one
// process").

#include "participant_pool.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <map>
#include <mutex>

#include "devre/runtime/participant.h"
#include "devre/runtime/security.h"
#include "participant_ids.h"

namespace devre {

using eprosima::fastdds::dds::DomainParticipantFactory;

namespace participant_pool {
namespace {

struct Pool {
  std::mutex mutex;
  bool enabled = false;
  std::multimap<std::string, eprosima::fastdds::dds::DomainParticipant*> kept;
};

Pool& pool() {
  static Pool instance;
  return instance;
}

}  // namespace

void enable() {
  std::lock_guard<std::mutex> lock(pool().mutex);
  pool().enabled = true;
}

std::size_t kept() {
  std::lock_guard<std::mutex> lock(pool().mutex);
  return pool().kept.size();
}

void clear() {
  std::multimap<std::string, eprosima::fastdds::dds::DomainParticipant*> gone;
  {
    std::lock_guard<std::mutex> lock(pool().mutex);
    gone.swap(pool().kept);
  }
  for (auto& [key, p] : gone) {
    DomainParticipantFactory::get_instance()->delete_participant(p);
    participant_ids::release(p);
  }
}

std::string key(int domain_id, const std::string& name, Network network) {
  {
    std::lock_guard<std::mutex> lock(pool().mutex);
    if (!pool().enabled) return "";
  }
  const security::Settings& sec = security::settings();
  return std::to_string(domain_id) + "|" + name + "|" + std::to_string(static_cast<int>(network)) + "|" +
         (sec.on() ? sec.keystore + "|" + sec.identity : std::string("-"));
}

eprosima::fastdds::dds::DomainParticipant* take(const std::string& key) {
  if (key.empty()) return nullptr;
  std::lock_guard<std::mutex> lock(pool().mutex);
  const auto it = pool().kept.find(key);
  if (it == pool().kept.end()) return nullptr;
  auto* p = it->second;
  pool().kept.erase(it);
  return p;
}

bool keep(const std::string& key, eprosima::fastdds::dds::DomainParticipant* p) {
  if (key.empty()) return false;
  std::lock_guard<std::mutex> lock(pool().mutex);
  if (!pool().enabled) return false;
  pool().kept.emplace(key, p);
  return true;
}

}  // namespace participant_pool

}  // namespace devre
