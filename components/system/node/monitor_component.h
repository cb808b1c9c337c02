#pragma once
// monitor: watches the heartbeats of the system and reports.
//   reads   system/health, sim/clock
//   params  rate_hz          loop rate [Hz], default 2
//           expect           components that must be alive, default every other instance
//           stale_after_s    a heartbeat older than this is a problem [s], default 3
//           report_period_s  log a summary this often [s], default 5, 0 = never
// Its own health goes to FAULT (with the reason in last_error) while any problem lasts.
// Heartbeats come once a wall second, so in lockstep their ages (and the report period) are
// measured on the monotonic wall clock, not on the scenario clock.

#include <mutex>
#include <optional>

#include "devre/runtime/node.h"
#include "system/heartbeat_table.h"

namespace devre {

class MonitorComponent final : public Component {
  DEVRE_NODE_HOOKS;

  // For tests and the console: a copy of what the monitor knows.
  std::map<std::string, Heartbeat> heartbeats() const;
  std::uint64_t clock_samples() const;
  std::vector<std::string> problems() const;

 private:
  std::int64_t stale_after_ns_ = 3'000'000'000;
  std::int64_t report_period_ns_ = 5'000'000'000;
  std::optional<HeartbeatTable> table_;
  Reader<system::Health> health_;
  Reader<system::Clock> clock_;
  std::int64_t started_ns_ = 0;
  std::int64_t next_report_ns_ = 0;
  std::uint64_t clock_samples_ = 0;
  std::vector<std::string> problems_;
  mutable std::mutex mutex_;
};

}  // namespace devre
