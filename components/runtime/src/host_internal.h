#pragma once
// What host.cc, host_lockstep.cc and host_follower.cc share: the host's per-component slot and, for the lockstep
// master, its view of a site. Private to the runtime.

#include <chrono>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "devre/runtime/host.h"

namespace devre {
namespace host_detail {

using steady = std::chrono::steady_clock;

inline steady::duration wall(double s) {
  return std::chrono::duration_cast<steady::duration>(std::chrono::duration<double>(s));
}

// Writers and readers per topic on a site.
using Totals = std::map<std::string, std::pair<std::uint32_t, std::uint32_t>, std::less<>>;

inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

inline std::string join_names(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

inline void add_marks(Marks& marks, const std::vector<system::WriterMark>& list) {
  for (const auto& m : list) marks[m.topic()][m.source_id()] = m.seq();
}

inline void add_counts(Totals& totals, const Totals& more) {
  for (const auto& [topic, wr] : more) {
    totals[topic].first += wr.first;
    totals[topic].second += wr.second;
  }
}

inline std::vector<system::EndpointCount> to_idl(const Totals& totals) {
  std::vector<system::EndpointCount> out;
  for (const auto& [topic, wr] : totals) {
    system::EndpointCount c;
    c.topic(topic);
    c.writers(wr.first);
    c.readers(wr.second);
    out.push_back(std::move(c));
  }
  return out;
}

inline Totals from_idl(const std::vector<system::EndpointCount>& list) {
  Totals t;
  for (const auto& c : list) t[c.topic()] = {c.writers(), c.readers()};
  return t;
}

}  // namespace host_detail

struct ComponentHost::Slot {
  const ComponentConfig* config;
  std::unique_ptr<Component> component;
  std::thread thread;
  Wakeup wakeup;
  std::mutex mutex;
  std::condition_variable cv;
  bool activated = false;  // activation finished, successfully or not
  bool ok = false;         // activation succeeded
  std::unique_ptr<Participant> bus;
  HealthBook book;
  std::unique_ptr<Context> ctx;
  // Lockstep: the component steps at next_due_ns = round(k * period) on the scenario clock.
  double period_ns = 0.0;
  std::uint64_t k = 0;
  std::int64_t next_due_ns = 0;
  std::uint64_t steps = 0;              // lockstep: steps taken and their wall time
  host_detail::steady::duration step_time{};
  // Data-triggered steps (`step: data`): the watchdog without data, and in real time the step
  // run by the thread that delivers a driving sample, serialised with the component's own by
  // step_mutex; `live` while the component may step (after activation, before deactivation).
  bool data = false;
  std::int64_t watchdog_ns = 0;
  std::mutex step_mutex;
  std::atomic<bool> live{false};
  std::atomic<host_detail::steady::rep> last_step{0};  // real time: steady ticks of the last step
  // Lockstep: the tick in which it last stepped, and its next step without data.
  std::uint64_t stepped_tick = 0;
  std::int64_t next_watchdog_ns = host_detail::kNever;
  Marks seen;  // lockstep: the marks of its driving topics when it last stepped
};

// A site of a lockstep run, as the master sees it.
struct ComponentHost::Site {
  std::vector<std::string> components;
  host_detail::Totals endpoints;
  bool matched = false;
  std::uint64_t acked = 0;
  std::int64_t next_due_ns = 0;
  std::vector<system::WriterMark> marks;
  std::set<std::string, std::less<>> triggers;  // the driving topics of its data-triggered components
  std::uint32_t acked_round = 0;
  std::int64_t next_watchdog_ns = host_detail::kNever;
  Marks seen;  // the marks of its triggers when it was last asked to step on them
};

namespace host_detail {

// True if a mark of `topics` in `marks` is past the one in `seen`.
inline bool advanced(const Marks& marks, const Marks& seen, const std::set<std::string, std::less<>>& topics) {
  for (const auto& topic : topics) {
    const auto now = marks.find(topic);
    if (now == marks.end()) continue;
    const auto before = seen.find(topic);
    for (const auto& [writer, seq] : now->second) {
      if (before == seen.end()) {
        if (seq > 0) return true;
        continue;
      }
      const auto b = before->second.find(writer);
      if (seq > (b == before->second.end() ? 0 : b->second)) return true;
    }
  }
  return false;
}

// The marks of `topics` only.
inline Marks restrict(const Marks& marks, const std::set<std::string, std::less<>>& topics) {
  Marks out;
  for (const auto& topic : topics) {
    if (const auto it = marks.find(topic); it != marks.end()) out.insert(*it);
  }
  return out;
}

}  // namespace host_detail

}  // namespace devre
