// devre fault: inject or clear a fault while a scenario runs (system/faults), and devre safety:
// the supervisor's state and the operator's reset (safety/status, safety/request).

#include <chrono>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/fault_list.h"
#include "devre/units.h"

namespace devre::cli {
namespace {

std::string seconds(std::int64_t ns) { return format_number(std::round(ns_to_s(ns) * 1000.0) / 1000.0) + " s"; }

}  // namespace

Action add_fault(CLI::App& app) {
  struct Options {
    std::string device, kind;
    std::optional<double> value;
    std::optional<double> for_s, at_s;
    int thruster = -1;
    double wait_s = 3.0;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("device", o->device,
                 "the device: a state sensor (compass1, depth, ...), leak, thrusters, or a lab's site (its link)")
      ->required();
  app.add_option("kind", o->kind,
                 "off, stuck, bias, drift, noise, garbage, delayed, intermittent, wrong (sensors); failed, degraded, "
                 "stuck (thrusters); lost, delayed (a site's link); or clear")
      ->required();
  app.add_option("value", o->value, "the kind's parameter: offset, rate_per_s, sigma, delay_s, probability, value or gain");
  app.add_option("--for", o->for_s, "how long [s] (default: to the end of the run)")->check(CLI::PositiveNumber);
  app.add_option("--at", o->at_s, "scenario time it starts at [s] (default: now)")->check(CLI::NonNegativeNumber);
  app.add_option("--thruster", o->thruster, "thrusters: the index (default: all)")->check(CLI::Range(0, 63));
  app.add_option("--wait", o->wait_s, "how long to wait for the run's state [s]")->capture_default_str();
  o->bus.add_to(app);
  app.footer(
      "Reads the run's faults (system/faults), its devices (system/health) and its clock (sim/clock), adds the fault\n"
      "from now (or --at) or, with `clear`, ends the device's faults now, and publishes the new list; the device\n"
      "applies it to its next reading or command. Every list is recorded with the run. In a lab (two sites or\n"
      "more) a site's name is its link: `devre fault console lost --for 10` drops every sample between the\n"
      "console site and the others. Faults and their parameters: docs/SAFETY.md. Exit 2: unknown device or\n"
      "kind, a bad parameter, an overlap.");
  return [o] {
    const auto tool = o->bus.tool_session("devre-fault", security::kOperator);
    if (!tool) return 2;
    auto faults_in = tool->reader(topics::kFaults, 16);
    auto health_in = tool->reader(topics::kHealth, 256);
    auto clock_in = tool->reader(topics::kSimClock, 64);
    std::optional<system::FaultList> list;
    std::optional<system::Clock> clock;
    std::map<std::string, std::string> kinds;  // running component -> its kind
    std::set<std::string> sites;               // the lab's sites its heartbeats name
    const auto drain = [&] {
      for (auto& f : faults_in.take()) {
        if (!list || f.header().stamp_ns() > list->header().stamp_ns()) list = std::move(f);
      }
      for (const auto& h : health_in.take()) {
        kinds[h.header().source_id()] = h.kind();
        if (!h.site().empty()) sites.insert(h.site());
      }
      for (auto& c : clock_in.take()) clock = std::move(c);
    };
    // Heartbeats come once a second: wait for the device's, or for the whole wait.
    tool->wait_for(o->wait_s, [&] {
      drain();
      // A site is a device once a second site is heard of (its link joins it to another).
      return list && clock && (kinds.count(o->device) > 0 || (sites.count(o->device) > 0 && sites.size() >= 2));
    });
    // A site's link is a device too (of a lab: two sites or more), unless a device has its name.
    if (sites.size() >= 2 && sites.count(o->device) > 0 &&
        (kinds.count(o->device) == 0 || faults::device_of_kind(kinds[o->device]) == faults::Device::kNone)) {
      kinds[o->device] = faults::kSiteKind;
    }
    if (!list || !clock) {
      std::cerr << "devre fault: no " << (!list ? topics::kFaults.info.name : topics::kSimClock.info.name) << " within "
                << o->wait_s << " s (is a scenario with sensors running on domain " << tool->domain_id() << "?)\n";
      return 1;
    }
    if (kinds.empty()) {
      // Not one heartbeat yet (discovery on a busy machine): nothing to tell an unknown device by.
      std::cerr << "devre fault: no heartbeat on " << topics::kHealth.info.name << " within " << o->wait_s
                << " s: the running devices are not known yet (a longer --wait?)\n";
      return 1;
    }
    const auto kind_of = kinds.find(o->device);
    if (kind_of == kinds.end()) {
      std::vector<std::string> devices;
      for (const auto& [name, kind] : kinds) {
        if (faults::device_of_kind(kind) != faults::Device::kNone) devices.push_back(name);
      }
      if (sites.size() >= 2) {
        for (const auto& s : sites) devices.push_back(s + " (site)");
      }
      std::cerr << "devre fault: unknown device '" << o->device << "' (running devices: " << join(devices) << ")\n";
      return 2;
    }
    const faults::Device cls = faults::device_of_kind(kind_of->second);
    if (cls == faults::Device::kNone) {
      std::cerr << "devre fault: '" << o->device << "' (" << kind_of->second
                << ") has no fault layer: faults act on the state sensors, the leak detector, the thrusters and a lab "
                   "site's link\n";
      return 2;
    }
    const std::int64_t now_ns = clock->scenario_time_ns();
    system::FaultList next = *list;
    if (o->kind == "clear") {
      next.faults().clear();
      int ended = 0;
      for (auto e : list->faults()) {
        // --thruster N ends that thruster's faults only (a fault of every thruster stays).
        const bool mine = e.device() == o->device && (o->thruster < 0 || e.thruster() == o->thruster);
        if (mine && e.end_ns() > now_ns) {
          ++ended;
          if (e.start_ns() >= now_ns) continue;  // not begun: dropped
          e.end_ns(now_ns);
        }
        next.faults().push_back(e);
      }
      if (ended == 0) {
        std::cout << o->device << ": no fault in force or to come\n";
        return 0;
      }
      next.change("devre fault: " + o->device + " cleared at " + seconds(now_ns));
    } else {
      const auto kind = faults::parse_kind(o->kind);
      if (!kind) {
        std::cerr << "devre fault: unknown fault kind '" << o->kind << "' (allowed for " << o->device << ": "
                  << join(faults::kinds_of(cls)) << ", clear)\n";
        return 2;
      }
      faults::Fault f;
      f.device = o->device;
      f.kind = *kind;
      f.start_ns = o->at_s ? s_to_ns(*o->at_s) : now_ns;
      f.end_ns = o->for_s ? f.start_ns + s_to_ns(*o->for_s) : faults::kForever;
      f.thruster = o->thruster;
      const std::string param = faults::param_of(*kind, cls);
      if (!param.empty() && !o->value) {
        std::cerr << "devre fault: " << o->kind << " needs its " << param << " (devre fault " << o->device << ' '
                  << o->kind << " VALUE)\n";
        return 2;
      }
      if (param.empty() && o->value) {
        std::cerr << "devre fault: " << o->kind << " takes no value\n";
        return 2;
      }
      f.value = o->value.value_or(0.0);
      if (const std::string why = faults::refusal(f, cls, 64); !why.empty()) {
        std::cerr << "devre fault: " << why << '\n';
        return 2;
      }
      for (const auto& e : list->faults()) {
        const bool same = e.device() == f.device && (e.thruster() < 0 || f.thruster < 0 || e.thruster() == f.thruster);
        if (same && f.start_ns < e.end_ns() && e.start_ns() < f.end_ns) {
          std::cerr << "devre fault: overlaps " << e.device() << ' ' << e.kind() << " from " << seconds(e.start_ns())
                    << (e.end_ns() == faults::kForever ? std::string() : " to " + seconds(e.end_ns()))
                    << ": one fault per device at a time (devre fault " << o->device << " clear)\n";
          return 2;
        }
      }
      next.faults().push_back(faults::to_entry(f, "devre fault"));
      next.change("devre fault: " + faults::describe(f));
    }
    auto writer = tool->writer(topics::kFaults);
    // Newer than the list in force, and not ahead of the run's clock (readers refuse that).
    const std::int64_t stamp = std::max(list->header().stamp_ns() + 1, clock->epoch_ns() + now_ns);
    if (!publish_matched(writer, next, stamp)) {
      std::cerr << "devre fault: no reader of " << topics::kFaults.info.name << " matched\n";
      return 1;
    }
    std::cout << next.change().substr(std::string("devre fault: ").size()) << '\n';
    return 0;
  };
}

Action add_safety(CLI::App& app) {
  struct Options {
    std::string action = "status";
    std::string reason;
    double wait_s = 3.0;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("action", o->action, "status (default) or reset")->check(CLI::IsMember({"status", "reset"}));
  app.add_option("--reason", o->reason, "reset: why, for the log");
  app.add_option("--wait", o->wait_s, "how long to wait for the supervisor [s]")->capture_default_str();
  o->bus.add_to(app);
  app.footer("status: the safety supervisor's level, the rules that tripped since the last reset and those holding now\n"
             "(safety/status). reset: asks it back to OK (safety/request); refused while a rule holds, and it says\n"
             "which. Rules and levels: docs/SAFETY.md.");
  return [o] {
    const auto tool = o->bus.tool_session("devre-safety", security::kOperator);
    if (!tool) return 2;
    auto status_in = tool->reader(topics::kSafetyStatus, 16);
    auto health_in = tool->reader(topics::kHealth, 256);
    std::optional<safety::SafetyStatus> status;
    std::optional<system::Health> health;  // the supervisor's
    const auto drain = [&] {
      for (auto& s : status_in.take()) status = std::move(s);
      for (auto& h : health_in.take()) {
        if (h.kind() == "safety") health = std::move(h);
      }
    };
    // The status is latched; the supervisor's heartbeat (its count of rejected requests, the
    // baseline a refusal is told by) comes once a second: a reset waits for both.
    tool->wait_for(o->wait_s, [&] {
      drain();
      return status.has_value() && (o->action == "status" || health.has_value());
    });
    if (!status) {
      std::cerr << "devre safety: no " << topics::kSafetyStatus.info.name << " within " << o->wait_s
                << " s (does the scenario on domain " << tool->domain_id() << " have a safety component?)\n";
      return 1;
    }
    const char* names[] = {"OK", "WARN", "ABORT", "EMERGENCY"};
    const auto print = [&](const safety::SafetyStatus& s) {
      std::cout << "level " << names[s.level()] << '\n';
      for (const auto& t : s.trips()) {
        std::cout << "  " << t.rule() << " (" << names[t.level()] << ") at " << seconds(t.since_ns()) << ": " << t.detail() << '\n';
      }
      if (!s.active().empty()) std::cout << "  holding now: " << join({s.active().begin(), s.active().end()}) << '\n';
    };
    if (o->action == "status") {
      print(*status);
      return 0;
    }
    if (!health) {
      std::cerr << "devre safety: no heartbeat of the supervisor within " << o->wait_s << " s\n";
      return 1;
    }
    const unsigned before = status->resets();
    const std::uint64_t rejected_before = health->rejected();
    auto writer = tool->writer(topics::kSafetyRequest);
    safety::SafetyRequest r;
    r.kind(safety::SAFETY_RESET);
    r.reason(o->reason);
    if (!publish_matched(writer, r, status->header().stamp_ns())) {
      std::cerr << "devre safety: the supervisor does not read " << topics::kSafetyRequest.info.name << '\n';
      return 1;
    }
    // Accepted: a status with one more reset. Refused: the supervisor counts the request rejected.
    const bool answered = tool->wait_for(o->wait_s, [&] {
      drain();
      return status->resets() > before || health->rejected() > rejected_before;
    });
    if (answered && status->resets() > before) {
      std::cout << "reset: ";
      print(*status);
      return 0;
    }
    if (!answered) {
      std::cerr << "devre safety: reset not answered within " << o->wait_s << " s\n";
      return 1;
    }
    // The supervisor's reason, without the topic and field it counts the request under.
    const std::string& why = health->last_reject();
    const auto at = why.find("refused: ");
    std::cerr << "devre safety: reset " << (at == std::string::npos ? why : why.substr(at)) << '\n';
    return 1;
  };
}

}  // namespace devre::cli
