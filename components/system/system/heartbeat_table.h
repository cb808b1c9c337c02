#pragma once
// The monitor's core, without DDS: the latest heartbeat of each component and which of the
// expected ones have gone quiet or report a fault.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace devre {

struct Heartbeat {
  std::string kind;
  std::string state;           // ComponentState enumerator without prefix ("ACTIVE")
  std::uint64_t samples_in = 0;
  std::uint64_t samples_out = 0;
  std::uint64_t rejected = 0;
  std::uint64_t errors = 0;
  std::string last_error;
  std::int64_t seen_ns = 0;    // monitor's clock when received
};

class HeartbeatTable {
 public:
  explicit HeartbeatTable(std::vector<std::string> expected) : expected_(std::move(expected)) {}
  void update(const std::string& name, Heartbeat beat) { table_[name] = std::move(beat); }
  // Problems at `now_ns`: expected components never seen or silent for longer than
  // `stale_after_ns`, and any component in FAULT. Empty if all is well.
  std::vector<std::string> problems(std::int64_t now_ns, std::int64_t stale_after_ns) const;
  const std::map<std::string, Heartbeat>& table() const { return table_; }
  // One line: "clock ACTIVE out=50, ..." for the log.
  std::string summary() const;

 private:
  std::vector<std::string> expected_;
  std::map<std::string, Heartbeat> table_;
};

}  // namespace devre
