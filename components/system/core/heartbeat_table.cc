#include "system/heartbeat_table.h"

#include <sstream>

namespace devre {

std::vector<std::string> HeartbeatTable::problems(std::int64_t now_ns, std::int64_t stale_after_ns) const {
  std::vector<std::string> out;
  for (const auto& name : expected_) {
    auto it = table_.find(name);
    if (it == table_.end()) {
      out.push_back(name + ": no heartbeat");
    } else if (it->second.state != "FINISHED" && now_ns - it->second.seen_ns > stale_after_ns) {
      std::ostringstream s;
      s << name << ": silent for " << static_cast<double>(now_ns - it->second.seen_ns) / 1e9 << " s";
      out.push_back(s.str());
    }
  }
  for (const auto& [name, beat] : table_) {
    if (beat.state == "FAULT") out.push_back(name + ": FAULT: " + beat.last_error);
  }
  return out;
}

std::string HeartbeatTable::summary() const {
  std::ostringstream s;
  bool first = true;
  for (const auto& [name, beat] : table_) {
    if (!first) s << ", ";
    first = false;
    s << name << ' ' << beat.state << " in=" << beat.samples_in << " out=" << beat.samples_out;
    if (beat.rejected != 0) s << " rejected=" << beat.rejected;
    if (beat.errors != 0) s << " errors=" << beat.errors;
  }
  return first ? std::string("no components seen") : s.str();
}

}  // namespace devre
