// devre latency: the reaction time of a running system, from the origins its samples carry
// (header.origin_ns, the stamp of the sensor sample a chain started from), with no traffic of its
// own: once a second the chain's p50/p99/max and every component's own latency from its heartbeat.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/latency.h"
#include "devre/runtime/host.h"

namespace devre::cli {

namespace {

std::string figures(const LatencySummary& s) {
  char line[160];
  std::snprintf(line, sizeof line, "n %5zu  p50 %9.1f us  p99 %9.1f us  max %9.1f us", s.n, s.p50, s.p99, s.max);
  return line;
}

}  // namespace

Action add_latency(CLI::App& app) {
  struct Options {
    std::string from;
    std::string to = std::string(topics::kSimThrusters.info.name);
    double duration_s = 0.0;
    bool components = true;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("--topic", o->from,
                 "measure from this topic's samples (paired with the --to samples of the same origin); default: from "
                 "the sensor sample each --to sample's chain started from");
  app.add_option("--to", o->to, "measure to this topic's samples (default: sim/thrusters, the propellers' applied speeds)");
  app.add_option("--duration", o->duration_s, "stop after this many seconds and print the whole run's figures (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("!--no-components", o->components, "leave out each component's own latency (from system/health)");
  o->bus.add_to(app);
  app.footer(
      "Each sample carries the stamp of the sensor sample its chain started from (header.origin_ns), through the\n"
      "driving inputs of the components on the way (navigation: the state sensors; lowlevel: nav/state; thrusters:\n"
      "actuators/thrusters). A --to sample's latency is its stamp minus that origin, or with --topic the stamp of the\n"
      "first --topic sample of the same origin: the time between them as the writers' clocks say (in real time the\n"
      "wall clock: the machines of a lab need synchronised clocks; in lockstep the scenario's). Each component's own\n"
      "figure is from the arrival of a driving sample to its next output, as its heartbeat reports it.");
  return [o] {
    const TopicInfo* to = find_topic("latency", o->to);
    if (to == nullptr) return 2;
    const TopicInfo* from = nullptr;
    if (!o->from.empty()) {
      from = find_topic("latency", o->from);
      if (from == nullptr) return 2;
      if (from->name == to->name) {
        std::cerr << "devre latency: --topic and --to are both " << to->name << ": give two topics of one chain\n";
        return 2;
      }
    }
    const auto tool = o->bus.tool_session("devre-latency", security::kObserver);
    if (!tool) return 2;
    Participant& p = tool->participant();
    Wakeup& wakeup = tool->wakeup();
    Reader<RawSample> to_in = p.raw_reader(*to, 4096, &wakeup, /*best_effort=*/true);
    Reader<RawSample> from_in;
    if (from != nullptr) from_in = p.raw_reader(*from, 4096, &wakeup, /*best_effort=*/true);
    Reader<system::Health> health_in;
    if (o->components) health_in = p.reader(topics::kHealth, 1024);

    const std::string chain = (from != nullptr ? std::string(from->name) : std::string("sensor")) + " -> " + std::string(to->name);
    std::cout << "devre latency: " << chain << " (Ctrl-C to stop)\n";
    OriginPairs pairs;
    std::vector<double> second, all;
    std::map<std::string, std::string> own;  // component -> its latest heartbeat's figures
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto next_line = start + std::chrono::seconds(1);
    const auto end = o->duration_s > 0 ? start + std::chrono::milliseconds(std::llround(o->duration_s * 1000))
                                       : clock::time_point::max();
    for (;;) {
      const bool stop = StopSignal::wait_for(std::chrono::milliseconds(0)) != 0 || clock::now() >= end;
      if (!stop) wakeup.wait_until(std::min({next_line, end, clock::now() + std::chrono::milliseconds(100)}));
      if (from_in) {
        for (const auto& s : from_in.take()) {
          const auto& h = s.header();
          if (h.origin_ns() != 0) pairs.upstream(h.origin_ns(), h.stamp_ns());
        }
      }
      for (const auto& s : to_in.take()) {
        const auto& h = s.header();
        if (h.origin_ns() == 0) continue;  // its chain has not started
        // Without --topic each origin is its own upstream sample: the chain began at its stamp.
        if (!from_in) pairs.upstream(h.origin_ns(), h.origin_ns());
        // The first --to sample of an origin is the reaction; later ones repeat it.
        if (const auto ns = pairs.downstream(h.origin_ns(), h.stamp_ns())) second.push_back(static_cast<double>(*ns) / 1e3);
      }
      if (health_in) {
        for (const auto& h : health_in.take()) {
          if (h.latency_samples() == 0) continue;
          LatencySummary l;
          l.n = h.latency_samples();
          l.p50 = h.latency_p50_us();
          l.p99 = h.latency_p99_us();
          l.max = h.latency_max_us();
          own[h.header().source_id()] = figures(l);
        }
      }
      if (clock::now() >= next_line || stop) {
        const double t = std::chrono::duration<double>(clock::now() - start).count();
        all.insert(all.end(), second.begin(), second.end());
        std::printf("%7.1f s  %-40s %s\n", t, chain.c_str(), figures(summarize(second)).c_str());
        for (const auto& [name, line] : own) std::printf("           %-40s %s\n", ("  " + name + " (own)").c_str(), line.c_str());
        own.clear();
        std::fflush(stdout);
        second.clear();
        next_line += std::chrono::seconds(1);
      }
      if (stop) break;
    }
    const LatencySummary total = summarize(all);
    std::printf("whole run  %-40s %s\n", chain.c_str(), figures(total).c_str());
    if (total.n == 0) {
      std::cerr << "devre latency: no sample on " << to->name << " carried an origin"
                << (from != nullptr ? " that a sample on " + std::string(from->name) + " had too" : std::string())
                << ": is a chain running on domain " << p.domain_id() << "?\n";
      return 1;
    }
    return 0;
  };
}

}  // namespace devre::cli
