#include "faults/faults.h"

#include <algorithm>
#include <cmath>

#include "devre/units.h"

namespace devre::faults {
namespace {

struct KindInfo {
  Kind kind;
  Device device;
  const char* param;  // its parameter key, or nullptr
  Range range;
};

const std::map<std::string, std::vector<KindInfo>>& kind_table() {
  static const std::map<std::string, std::vector<KindInfo>> table{
      {"off", {{Kind::kOff, Device::kReadings, nullptr, {}}, {Kind::kOff, Device::kSwitch, nullptr, {}}}},
      {"stuck",
       {{Kind::kStuck, Device::kReadings, nullptr, {}},
        {Kind::kStuck, Device::kSwitch, nullptr, {}},
        {Kind::kStuck, Device::kThrusters, nullptr, {}}}},
      {"bias", {{Kind::kBias, Device::kReadings, "offset", Range::between(-1e6, 1e6)}}},
      {"drift", {{Kind::kDrift, Device::kReadings, "rate_per_s", Range::between(-1e6, 1e6)}}},
      {"noise", {{Kind::kNoise, Device::kReadings, "sigma", Range::positive()}}},
      {"garbage", {{Kind::kGarbage, Device::kReadings, nullptr, {}}}},
      {"delayed",
       {{Kind::kDelayed, Device::kReadings, "delay_s", {0.0, 3600.0, true}},
        {Kind::kDelayed, Device::kSwitch, "delay_s", {0.0, 3600.0, true}},
        {Kind::kDelayed, Device::kLink, "delay_s", {0.0, 3600.0, true}}}},
      {"lost", {{Kind::kLost, Device::kLink, nullptr, {}}}},
      {"intermittent",
       {{Kind::kIntermittent, Device::kReadings, "probability", {0.0, 1.0, true}},
        {Kind::kIntermittent, Device::kSwitch, "probability", {0.0, 1.0, true}}}},
      {"wrong",
       {{Kind::kWrong, Device::kReadings, "value", Range::between(-1e9, 1e9)},
        {Kind::kWrong, Device::kSwitch, "value", Range::between(0.0, 1.0)}}},
      {"failed", {{Kind::kFailed, Device::kThrusters, nullptr, {}}}},
      {"degraded", {{Kind::kDegraded, Device::kThrusters, "gain", Range::between(0.0, 1.0)}}},
  };
  return table;
}

const char* device_text(Device d) {
  switch (d) {
    case Device::kReadings: return "a sensor's readings";
    case Device::kSwitch: return "a switch (the leak detector)";
    case Device::kThrusters: return "the thrusters";
    case Device::kLink: return "a site's link";
    case Device::kNone: break;
  }
  return "this device";
}

const KindInfo* info_of(Kind kind, Device device) {
  for (const auto& [name, infos] : kind_table()) {
    for (const auto& i : infos) {
      if (i.kind == kind && i.device == device) return &i;
    }
  }
  return nullptr;
}

}  // namespace

const char* to_string(Kind kind) {
  // The name the kind table gives it (the table has every kind).
  for (const auto& [name, infos] : kind_table()) {
    if (infos.front().kind == kind) return name.c_str();
  }
  return "?";
}

Device device_of_kind(const std::string& component_kind) {
  if (component_kind == "compass" || component_kind == "speed" || component_kind == "depth" || component_kind == "bottle") {
    return Device::kReadings;
  }
  if (component_kind == "leak") return Device::kSwitch;
  if (component_kind == "thrusters") return Device::kThrusters;
  if (component_kind == kSiteKind) return Device::kLink;
  return Device::kNone;
}

std::optional<Kind> parse_kind(const std::string& name) {
  const auto k = kind_table().find(name);
  if (k == kind_table().end()) return std::nullopt;
  return k->second.front().kind;
}

std::vector<std::string> kinds_of(Device device) {
  std::vector<std::string> names;
  for (const auto& [n, infos] : kind_table()) {
    if (std::any_of(infos.begin(), infos.end(), [&](const KindInfo& i) { return i.device == device; })) names.push_back(n);
  }
  return names;
}

std::string param_of(Kind kind, Device device) {
  const KindInfo* i = info_of(kind, device);
  return i != nullptr && i->param != nullptr ? i->param : "";
}

std::string refusal(const Fault& f, Device cls, int thrusters) {
  if (cls == Device::kNone) {
    return "'" + f.device + "' has no fault layer: faults act on the state sensors (compass, speed, depth, bottle), "
           "the leak detector, the thrusters and a lab site's link";
  }
  const KindInfo* i = info_of(f.kind, cls);
  if (i == nullptr) {
    return std::string("'") + to_string(f.kind) + "' is not a fault of " + device_text(cls) + " (allowed: " +
           join(kinds_of(cls)) + ")";
  }
  if (i->param != nullptr && !i->range.contains(f.value)) {
    return std::string(i->param) + " " + format_number(f.value) + " outside " + i->range.describe();
  }
  if (f.start_ns < 0) return "starts before the run (" + format_number(ns_to_s(f.start_ns)) + " s)";
  if (f.end_ns <= f.start_ns) return "ends before it starts";
  if (cls == Device::kThrusters && f.thruster >= thrusters) {
    return "thruster " + std::to_string(f.thruster) + ": the vehicle has " + std::to_string(thrusters) + " (0 to " +
           std::to_string(thrusters - 1) + ")";
  }
  if (cls != Device::kThrusters && f.thruster >= 0) return "a thruster index on a sensor";
  return "";
}

std::string describe(const Fault& f) {
  std::string s = f.device + " " + to_string(f.kind);
  const Device cls = f.thruster >= 0 || f.kind == Kind::kFailed || f.kind == Kind::kDegraded ? Device::kThrusters
                                                                                              : Device::kReadings;
  if (const std::string p = param_of(f.kind, cls); !p.empty()) s += " " + p + " " + format_number(f.value);
  if (f.thruster >= 0) s += " (thruster " + std::to_string(f.thruster) + ")";
  s += " from " + format_number(ns_to_s(f.start_ns)) + " s";
  if (f.end_ns != kForever) s += " to " + format_number(ns_to_s(f.end_ns)) + " s";
  return s;
}

std::vector<Fault> read_faults(const ConfigNode& list, const std::map<std::string, std::string>& devices) {
  std::vector<Fault> out;
  std::vector<ConfigNode> nodes;
  if (!list.defined()) return out;
  for (const auto& item : list.items()) {
    if (!item.is_map()) item.fail("", "a fault is a map: {device, kind, at_s, for_s or until_s, ...}");
    Fault f;
    const auto dev = item.entry("device", devices, "device");
    f.device = dev->first;
    const Device device = device_of_kind(dev->second);
    if (device == Device::kNone) {
      item.fail("device", "'" + f.device + "' (" + dev->second +
                              ") has no fault layer: faults act on the state sensors (compass, speed, depth, "
                              "bottle), the leak detector, the thrusters and a lab site's link");
    }
    const auto k = item.entry("kind", kind_table(), "fault kind");
    const std::string& kind = k->first;
    const auto info = std::find_if(k->second.begin(), k->second.end(), [&](const KindInfo& i) { return i.device == device; });
    if (info == k->second.end()) {
      item.fail("kind", "'" + kind + "' is not a fault of " + device_text(device) + " (allowed: " + join(kinds_of(device)) + ")");
    }
    f.kind = info->kind;
    std::vector<std::string> keys{"device", "kind", "at_s", "for_s", "until_s"};
    if (info->param != nullptr) keys.push_back(info->param);
    if (device == Device::kThrusters) keys.push_back("thruster");
    item.allow_keys(keys);
    const double at = item.number("at_s", Range::at_least(0.0));
    f.start_ns = s_to_ns(at);
    if (item.has("for_s") && item.has("until_s")) item.fail("until_s", "give for_s or until_s, not both");
    if (item.has("for_s")) f.end_ns = f.start_ns + s_to_ns(item.number("for_s", Range::positive()));
    if (item.has("until_s")) {
      const double until = item.number("until_s");
      if (!(until > at)) item.fail("until_s", "must be after at_s (" + format_number(at) + " s)");
      f.end_ns = s_to_ns(until);
    }
    if (info->param != nullptr) f.value = item.number(info->param, info->range);
    if (device == Device::kThrusters) f.thruster = static_cast<int>(item.integer_or("thruster", -1, Range::between(-1, 63)));
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Fault& g = out[i];
      const bool same = g.device == f.device && (g.thruster < 0 || f.thruster < 0 || g.thruster == f.thruster);
      if (same && f.start_ns < g.end_ns && g.start_ns < f.end_ns) {
        item.fail("at_s", "overlaps the fault of " + f.device + " at line " + std::to_string(nodes[i].line()) +
                              ": one fault per device at a time");
      }
    }
    out.push_back(f);
    nodes.push_back(item);
  }
  return out;
}

ReadingFaults::ReadingFaults(std::vector<Fault> faults, std::uint64_t seed) : faults_(std::move(faults)), rng_(seed) {}

void ReadingFaults::replace(std::vector<Fault> faults) {
  faults_ = std::move(faults);
  // A stuck fault still in force holds the same value: the clean history stops at its start.
  stuck_of_ = nullptr;
}

void ThrusterFaults::replace(std::vector<Fault> faults) {
  // What each stuck fault holds is kept for the same fault in the new list.
  std::map<std::size_t, std::vector<double>> kept;
  for (const auto& [i, held] : stuck_) {
    for (std::size_t j = 0; j < faults.size(); ++j) {
      if (faults[j] == faults_[i]) kept[j] = held;
    }
  }
  faults_ = std::move(faults);
  stuck_ = std::move(kept);
}

const Fault* ReadingFaults::active(std::int64_t t_ns) const {
  for (const auto& f : faults_) {
    if (f.active_at(t_ns)) return &f;
  }
  return nullptr;
}

void ReadingFaults::apply(double value, std::int64_t stamp_ns, std::int64_t now_ns, std::vector<Out>& out) {
  // What a delay held and is now due goes first, in stamp order (it was measured earlier).
  while (!held_.empty() && held_.front().stamp_ns + s_to_ns(active_delay_s_) <= now_ns) {
    out.push_back(held_.front());
    held_.erase(held_.begin());
  }
  const Fault* f = active(stamp_ns);
  if (f == nullptr) {
    // Out of the fault: what a delay still holds goes before this reading, in stamp order.
    out.insert(out.end(), held_.begin(), held_.end());
    held_.clear();
    stuck_of_ = nullptr;
    last_clean_ = value;
    out.push_back({value, stamp_ns});
    return;
  }
  ++altered_;
  switch (f->kind) {
    case Kind::kOff: return;
    case Kind::kStuck:
      if (stuck_of_ != f) {
        stuck_of_ = f;
        stuck_ = last_clean_;
      }
      if (stuck_) out.push_back({*stuck_, stamp_ns});
      return;
    case Kind::kBias: out.push_back({value + f->value, stamp_ns}); return;
    case Kind::kDrift: out.push_back({value + f->value * ns_to_s(stamp_ns - f->start_ns), stamp_ns}); return;
    case Kind::kNoise: out.push_back({value + std::normal_distribution<double>(0.0, f->value)(rng_), stamp_ns}); return;
    case Kind::kGarbage:
      out.push_back({garbage_k_++ % 2 == 0 ? std::nan("") : std::numeric_limits<double>::infinity(), stamp_ns});
      return;
    case Kind::kDelayed:
      active_delay_s_ = f->value;
      held_.push_back({value, stamp_ns});
      return;
    case Kind::kIntermittent:
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) >= f->value) out.push_back({value, stamp_ns});
      return;
    case Kind::kWrong: out.push_back({f->value, stamp_ns}); return;
    case Kind::kFailed:
    case Kind::kDegraded:
    case Kind::kLost: return;  // not reading faults (read_faults refuses them)
  }
}

std::vector<double> ThrusterFaults::apply(const std::vector<double>& omega_radps, std::int64_t now_ns) {
  std::vector<double> out = omega_radps;
  bool any = false;
  for (std::size_t k = 0; k < faults_.size(); ++k) {
    const Fault& f = faults_[k];
    if (!f.active_at(now_ns)) {
      stuck_.erase(k);
      continue;
    }
    any = true;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (f.thruster >= 0 && static_cast<std::size_t>(f.thruster) != i) continue;
      switch (f.kind) {
        case Kind::kFailed: out[i] = 0.0; break;
        case Kind::kDegraded: out[i] *= f.value; break;
        case Kind::kStuck: {
          auto [it, fresh] = stuck_.try_emplace(k, last_clean_.size() == out.size() ? last_clean_ : std::vector<double>(out.size(), 0.0));
          out[i] = it->second[i];
          break;
        }
        default: break;
      }
    }
  }
  if (any) ++altered_;
  else last_clean_ = omega_radps;
  return out;
}

LinkFaults::Verdict LinkFaults::judge(std::string_view from, std::string_view to, std::int64_t stamp_ns) const {
  Verdict v;
  if (from.empty() || to.empty() || from == to) return v;
  for (const auto& f : faults_) {
    if ((f.device != from && f.device != to) || !f.active_at(stamp_ns)) continue;
    v.fault = &f;
    if (f.kind == Kind::kLost) {
      v.drop = true;
      return v;  // lost wins over a delay on the other end
    }
    if (f.kind == Kind::kDelayed) v.due_ns = std::max(v.due_ns, stamp_ns + s_to_ns(f.value));
  }
  return v;
}

}  // namespace devre::faults
