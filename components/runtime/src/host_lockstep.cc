// The lockstep protocol of the host (host.h): the watchdog, the relaxation of site-local topics,
// which components are due at a tick, the master that publishes the ticks and collects the
// sites' acknowledgements (the follower: host_follower.cc).
#include "devre/runtime/host.h"

#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <iterator>
#include <limits>
#include <set>

#include "host_internal.h"

namespace devre {

using namespace host_detail;  // NOLINT: the lockstep helpers shared with the follower

void ComponentHost::run_lockstep() {
  // A component that never returns from step() blocks the clock: the watchdog names it.
  std::thread watchdog([this] {
    const auto limit = wall(options_.clock.timeout_s);
    std::uint64_t seen = progress_.load();
    auto since = steady::now();
    std::unique_lock<std::mutex> lock(watchdog_mutex_);
    while (!scheduler_done_) {
      watchdog_cv_.wait_for(lock, std::chrono::milliseconds(50));
      const std::uint64_t now_progress = progress_.load();
      if (now_progress != seen) {
        seen = now_progress;
        since = steady::now();
        continue;
      }
      const Slot* s = stepping_.load(std::memory_order_acquire);
      if (s == nullptr) {
        // No step in flight: nothing can hang. (Counted from here, not from the watchdog's start:
        // a start-up that waits longer than the limit for the sites to match, as a secured lab's
        // may, is no hung step.)
        since = steady::now();
        continue;
      }
      if (steady::now() - since > limit && !hung_.load()) {
        hung_.store(true);
        lock.unlock();
        finish(true, "lockstep: " + s->config->name + " has not returned from its step at t = " +
                         std::to_string(ns_to_s(clock_->now_ns())) + " s for " +
                         std::to_string(static_cast<int>(options_.clock.timeout_s)) + " s: it hangs");
        lock.lock();
      }
    }
  });
  // The protocol's own participant and endpoints live here, so that they are deleted under the
  // teardown lock like every component's (see run()).
  std::unique_ptr<Participant> proto;
  Wakeup wake;
  Reader<system::LockstepAck> acks;
  Writer<system::Clock> ticks_out;
  Reader<system::Clock> ticks_in;
  Writer<system::LockstepAck> ack_out;
  try {
    const ClockOptions& co = options_.clock;
    proto = std::make_unique<Participant>(options_.domain_id, std::string(kLockstepParticipant) + "@" + co.site, participant_network(), clock_.get());
    proto->enable_lockstep();
    proto->set_stamp_tolerance_ns(kNever / 4);
    if (co.master) {
      acks = proto->reader(topics::kLockstep, 4096, &wake);
      ticks_out = proto->writer(topics::kSimClock, {common::SOURCE_VIRTUAL, "lockstep@" + co.site}, false);
      lockstep_master(wake, acks, ticks_out);
    } else {
      ticks_in = proto->reader(topics::kSimClock, 1 << 16, &wake);
      ack_out = proto->writer(topics::kLockstep, {common::SOURCE_VIRTUAL, co.site}, false);
      lockstep_follower(wake, ticks_in, ack_out);
    }
  } catch (const std::exception& e) {
    finish(true, std::string("lockstep: ") + e.what());
  }
  {
    std::lock_guard<std::mutex> teardown(teardown_mutex_);
    acks.reset();
    ticks_out.reset();
    ticks_in.reset();
    ack_out.reset();
  }
  {
    std::lock_guard<std::mutex> lock(watchdog_mutex_);
    scheduler_done_ = true;
  }
  watchdog_cv_.notify_all();
  watchdog.join();
  // The participant once every component's endpoints are gone (run(): endpoints first).
  await_released();
  std::lock_guard<std::mutex> teardown(teardown_mutex_);
  proto.reset();
}

void ComponentHost::relax_local_topics(const Totals& totals) {
  if (in_process_) return;  // already best effort
  // Through a discovery server (Fast DDS 2.9) endpoints made after the first discovery are not
  // always relayed: three_host_test's discovery-server case saw the simulator site's recreated
  // reader of sim/thrusters never match its writer beside it (in 1 of 3 runs after the lockstep
  // case, either order of recreation), and the run stopped at start-up. Such a lab keeps its
  // site-local topics reliable: slower, and every endpoint discovered once.
  if (const char* servers = std::getenv("ROS_DISCOVERY_SERVER");
      options_.network == Network::kLab && servers != nullptr && *servers != '\0') {
    spdlog::info("lockstep: through a discovery server: this site's own topics stay reliable");
    return;
  }
  Totals local;
  for (const auto& slot : slots_) add_counts(local, slot->bus->endpoint_counts());
  // A reader whose topic is written in this process only is served inside write() (best effort,
  // lossless); a writer whose readers are all here too needs the reliable protocol for nobody. So
  // a topic written here and read elsewhere as well (a recorder on the surface site records
  // everything) keeps a reliable writer for its remote readers and best-effort readers here.
  std::set<std::string, std::less<>> readers, writers;
  for (const auto& [topic, counts] : local) {
    const auto it = totals.find(topic);
    const TopicInfo* info = topics::find_named(topic);
    if (it == totals.end() || info == nullptr || info->profile == qos::kLatched) continue;
    const auto [local_writers, local_readers] = counts;
    if (local_writers > 0 && it->second.first == local_writers && local_readers > 0) readers.insert(topic);
    if (it->second == counts) writers.insert(topic);
  }
  auto list = [](const std::set<std::string, std::less<>>& topics) {
    std::string out;
    for (const auto& t : topics) out += (out.empty() ? "" : ", ") + t;
    return out;
  };
  if (!writers.empty()) spdlog::info("lockstep: topics of this site only, best effort: {}", list(writers));
  std::set<std::string, std::less<>> read_only;
  std::set_difference(readers.begin(), readers.end(), writers.begin(), writers.end(),
                      std::inserter(read_only, read_only.end()));
  if (!read_only.empty()) {
    spdlog::info("lockstep: written on this site and read elsewhere too, best-effort readers here: {}", list(read_only));
  }
  // Every reader before any writer (Participant::relax says why).
  for (const auto& slot : slots_) slot->bus->relax(readers, Participant::Endpoints::kReaders);
  for (const auto& slot : slots_) slot->bus->relax(writers, Participant::Endpoints::kWriters);
}

std::string ComponentHost::step_on_marks(Slot& s) {
  std::string missing;
  const auto t0 = steady::now();
  if (!s.bus->wait_marks(marks_, t0 + wall(options_.clock.timeout_s), &missing)) {
    return s.config->name + " waited " + std::to_string(static_cast<int>(options_.clock.timeout_s)) + " s for its inputs: " +
           missing;
  }
  stepping_.store(&s, std::memory_order_release);
  step_slot(s);
  stepping_.store(nullptr, std::memory_order_release);
  progress_.fetch_add(1, std::memory_order_relaxed);
  s.step_time += steady::now() - t0;
  ++s.steps;
  return "";
}

std::string ComponentHost::step_due(std::int64_t t) {
  std::vector<Slot*> due;
  for (auto& slot : slots_) {
    if (slot->next_due_ns == t) due.push_back(slot.get());
  }
  // One after another in this thread: a step sees only samples written before the tick, so the
  // order does not change what any component computes, and no thread hand-off is paid.
  for (Slot* s : due) {
    if (std::string e = step_on_marks(*s); !e.empty()) return e;
  }
  for (Slot* s : due) {
    ++s->k;
    s->next_due_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(s->k) * s->period_ns));
  }
  return "";
}

namespace {

// A data-triggered component not yet stepped in `tick` whose driving topics' marks moved since it
// last stepped (fed), or whose watchdog is due at `t` (starved).
template <typename Slot>
bool fed(const Slot& s, const Marks& marks, std::uint64_t tick) {
  return s.data && s.stepped_tick != tick && advanced(marks, s.seen, s.bus->drive().topics());
}
template <typename Slot>
bool starved(const Slot& s, std::int64_t t, std::uint64_t tick) {
  return s.data && s.stepped_tick != tick && s.next_watchdog_ns <= t;
}

}  // namespace

bool ComponentHost::triggered_pending(std::uint64_t tick) const {
  return std::any_of(slots_.begin(), slots_.end(), [&](const auto& s) { return fed(*s, marks_, tick); });
}

bool ComponentHost::watchdog_pending(std::int64_t t, std::uint64_t tick) const {
  return std::any_of(slots_.begin(), slots_.end(), [&](const auto& s) { return starved(*s, t, tick); });
}

std::int64_t ComponentHost::next_watchdog_ns() const {
  std::int64_t t = kNever;
  for (const auto& s : slots_) {
    if (s->data) t = std::min(t, s->next_watchdog_ns);
  }
  return t;
}

std::string ComponentHost::step_triggered(std::int64_t t, std::uint64_t tick, bool watchdog) {
  // Decided on the round's marks before any steps, so that the order of the slots changes nothing:
  // an output of this round drives the next round's steps.
  std::vector<Slot*> go;
  for (auto& slot : slots_) {
    if (fed(*slot, marks_, tick) || (watchdog && starved(*slot, t, tick))) go.push_back(slot.get());
  }
  for (Slot* s : go) {
    if (std::string e = step_on_marks(*s); !e.empty()) return e;
    s->stepped_tick = tick;
    s->next_watchdog_ns = t + s->watchdog_ns;
    s->seen = restrict(marks_, s->bus->drive().topics());
  }
  return "";
}

void ComponentHost::lockstep_master(Wakeup& wake, Reader<system::LockstepAck>& acks, Writer<system::Clock>& ticks_out) {
  const ClockOptions& co = options_.clock;

  std::map<std::string, Site> sites;
  std::set<std::string> local;
  for (const auto& slot : slots_) local.insert(slot->config->name);
  std::string fault;
  auto handle = [&](const system::LockstepAck& a, bool running) {
    const std::string& name = a.header().source_id();
    switch (a.phase()) {
      case system::LOCKSTEP_READY: {
        if (running && !sites.count(name)) {
          spdlog::warn("lockstep: site {} came up after the start; ignored", name);
          return;
        }
        Site& s = sites[name];
        s.components = a.components();
        s.endpoints = from_idl(a.endpoints());
        s.triggers = {a.triggers().begin(), a.triggers().end()};
        s.next_watchdog_ns = a.next_watchdog_ns();
        break;
      }
      case system::LOCKSTEP_MATCHED:
      case system::LOCKSTEP_DONE: {
        auto it = sites.find(name);
        if (it == sites.end()) return;
        it->second.matched = true;
        it->second.acked = a.tick();
        it->second.acked_round = a.round();
        it->second.next_due_ns = a.next_due_ns();
        it->second.next_watchdog_ns = a.next_watchdog_ns();
        it->second.marks = a.marks();
        break;
      }
      case system::LOCKSTEP_FAULT:
        if (fault.empty()) fault = "site " + name + ": " + a.error();
        break;
    }
  };
  auto drain = [&](bool running) {
    for (const auto& a : acks.take()) handle(a, running);
  };
  auto publish = [&](system::Clock& c) {
    c.lockstep(true);
    c.rate(co.speed);
    c.epoch_ns(0);
    ticks_out.write_stamped(c, c.scenario_time_ns());
  };
  std::optional<steady::time_point> ticking_since;
  auto stop_all = [&](const std::string& why, bool failed) {
    if (ticking_since) tick_wall_s_.store(std::chrono::duration<double>(steady::now() - *ticking_since).count());
    system::Clock c;
    c.phase(system::CLOCK_STOP);
    c.scenario_time_ns(clock_->now_ns());
    c.tick(ticks_.load());
    c.reason((failed ? "fault: " : "") + why);
    publish(c);
    ticks_out.wait_acknowledged(std::chrono::milliseconds(2000));
    finish(failed, "lockstep: " + why);
  };

  // 1. Every instance of the run is hosted somewhere.
  const auto startup_deadline = steady::now() + wall(co.startup_timeout_s);
  for (;;) {
    drain(false);
    std::vector<std::string> missing;
    std::map<std::string, std::string> where;
    for (const auto& n : local) where[n] = co.site;
    for (const auto& [site, s] : sites) {
      for (const auto& n : s.components) {
        if (where.count(n) && where[n] != site) {
          stop_all("instance " + n + " is hosted twice (sites " + where[n] + " and " + site + ")", true);
          return;
        }
        where[n] = site;
      }
    }
    for (const auto& n : co.expected) {
      if (!where.count(n)) missing.push_back(n);
    }
    if (!fault.empty()) return stop_all(fault, true);
    if (missing.empty()) break;
    if (stop_.load()) return stop_all("stopped before the start", false);
    if (steady::now() > startup_deadline) {
      return stop_all("no site hosts " + join_names(missing) + " after " + std::to_string(static_cast<int>(co.startup_timeout_s)) +
                          " s: start their sites (devre node --scenario S --site NAME --clock lockstep)",
                      true);
    }
    wake.wait_until(steady::now() + std::chrono::milliseconds(20));
  }

  // 2. Every endpoint matches its peers (else the first samples could be lost to discovery).
  Totals totals;
  for (const auto& slot : slots_) add_counts(totals, slot->bus->endpoint_counts());
  for (const auto& [name, s] : sites) add_counts(totals, s.endpoints);
  relax_local_topics(totals);
  auto publish_match = [&] {
    system::Clock c;
    c.phase(system::CLOCK_MATCH);
    c.endpoints(to_idl(totals));
    publish(c);
  };
  const auto match_deadline = steady::now() + wall(co.startup_timeout_s);
  while (ticks_out.matched() < sites.size()) {
    if (steady::now() > match_deadline || stop_.load()) return stop_all("the other sites never subscribed to sim/clock", true);
    wake.wait_until(steady::now() + std::chrono::milliseconds(5));
  }
  publish_match();
  for (;;) {
    std::size_t ready_again = 0;
    for (const auto& a : acks.take()) {
      if (a.phase() == system::LOCKSTEP_READY) ++ready_again;  // it missed the match: say it again
      handle(a, true);
    }
    if (ready_again > 0) publish_match();
    if (!fault.empty()) return stop_all(fault, true);
    std::string why;
    bool all = true;
    for (const auto& slot : slots_) all = all && slot->bus->endpoints_matched(totals, &why);
    for (const auto& [name, s] : sites) {
      if (!s.matched) {
        all = false;
        why = "site " + name + " has not matched";
      }
    }
    if (all) break;
    if (stop_.load()) return stop_all("stopped before the start", false);
    if (steady::now() > match_deadline) return stop_all("endpoints never matched: " + why, true);
    wake.wait_until(steady::now() + std::chrono::milliseconds(2));
  }
  spdlog::info("lockstep: {} site(s) matched; clock starts{}", sites.size() + 1,
               co.speed > 0 ? " at " + std::to_string(co.speed) + "x real time" : " (as fast as possible)");

  // 3. Ticks.
  const auto timeout = wall(co.timeout_s);
  auto answered = [](const Site& s, std::uint64_t tick, std::uint32_t round) {
    return s.acked > tick || (s.acked == tick && s.acked_round >= round);
  };
  // Every writer's mark, here and on the other sites (as they last said).
  auto collect_marks = [&] {
    marks_.clear();
    for (const auto& slot : slots_) add_marks(marks_, slot->bus->writer_marks());
    for (const auto& [name, s] : sites) add_marks(marks_, s.marks);
  };
  // Waits for the DONE of `round` of `tick` from every site in `due`; returns why not ("" if all).
  auto await_sites = [&](std::uint64_t tick, std::uint32_t round, const std::vector<std::string>& due) -> std::string {
    const auto site_deadline = steady::now() + timeout;
    const std::int64_t t = lockstep_clock_->now_ns();
    for (;;) {
      drain(true);
      if (!fault.empty()) return fault;
      std::vector<std::string> late;
      for (const auto& n : due) {
        if (!answered(sites[n], tick, round)) late.push_back(n);
      }
      if (late.empty()) return "";
      if (stop_.load()) return "stopped at t = " + std::to_string(ns_to_s(t)) + " s";
      if (steady::now() > site_deadline) {
        std::string who;
        for (const auto& n : late) who += (who.empty() ? "" : "; ") + n + " (" + join_names(sites[n].components) + ")";
        return "site " + who + " did not finish tick " + std::to_string(tick) + (round > 0 ? " round " + std::to_string(round) : "") +
               " (t = " + std::to_string(ns_to_s(t)) + " s) within " + std::to_string(static_cast<int>(co.timeout_s)) +
               " s: it died or hangs";
      }
      wake.wait_until(std::min(site_deadline, steady::now() + std::chrono::milliseconds(50)));
    }
  };
  // A local step that waited in vain for its inputs most often waited on a site that died with them
  // in flight: the site of the writer it waited for is named, as is a due site that has not
  // answered in that time.
  auto local_failure = [&](const std::string& e, std::uint64_t tick, std::uint32_t round, std::int64_t t,
                           const std::vector<std::string>& due) {
    drain(true);
    std::string who;
    for (const auto& [n, site] : sites) {
      const bool writer_here = std::any_of(site.components.begin(), site.components.end(), [&](const std::string& name) {
        return e.find(" of " + name + " never arrived") != std::string::npos;
      });
      const bool late = std::find(due.begin(), due.end(), n) != due.end() && !answered(site, tick, round);
      if (writer_here || late) who += (who.empty() ? "" : "; ") + n + " (" + join_names(site.components) + ")";
    }
    if (who.empty()) return e;
    return "site " + who + " did not finish tick " + std::to_string(tick) + " (t = " + std::to_string(ns_to_s(t)) +
           " s) within " + std::to_string(static_cast<int>(co.timeout_s)) + " s: it died or hangs (" + e + ")";
  };
  // sim/clock TICK of `round` of `tick` at `t` for the sites in `due`, with the marks in force.
  auto tick_message = [&](std::uint64_t tick, std::uint32_t round, bool watchdog, std::int64_t t,
                          const std::vector<std::string>& due) {
    system::Clock c;
    c.phase(system::CLOCK_TICK);
    c.tick(tick);
    c.round(round);
    c.watchdog(watchdog);
    c.scenario_time_ns(t);
    c.due(due);
    for (const auto& [topic, writers] : marks_) {
      for (const auto& [source, seq] : writers) {
        system::WriterMark m;
        m.topic(topic);
        m.source_id(source);
        m.seq(seq);
        c.marks().push_back(std::move(m));
      }
    }
    return c;
  };
  // Data-triggered steps anywhere (else a tick has its periodic round only).
  const bool any_data = std::any_of(slots_.begin(), slots_.end(), [](const auto& s) { return s->data; }) ||
                        std::any_of(sites.begin(), sites.end(), [](const auto& s) { return !s.second.triggers.empty(); });
  const std::int64_t end_ns = co.duration_s > 0 ? s_to_ns(co.duration_s) : kNever;
  const auto wall_start = steady::now();
  ticking_since = wall_start;
  for (std::uint64_t tick = 1;; ++tick) {
    std::int64_t t = kNever;
    for (const auto& slot : slots_) t = std::min(t, slot->next_due_ns);
    t = std::min(t, next_watchdog_ns());
    for (const auto& [name, s] : sites) t = std::min({t, s.next_due_ns, s.next_watchdog_ns});
    if (t > end_ns) return stop_all("duration reached (" + std::to_string(co.duration_s) + " s of scenario time)", false);
    if (stop_.load()) return stop_all("stopped at t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s", false);
    if (co.speed > 0) std::this_thread::sleep_until(wall_start + wall(ns_to_s(t) / co.speed));

    collect_marks();
    std::vector<std::string> due_sites;
    for (const auto& [name, s] : sites) {
      if (s.next_due_ns == t) due_sites.push_back(name);
    }
    lockstep_clock_->set_ns(t);
    if (!due_sites.empty()) {
      system::Clock c = tick_message(tick, 0, false, t, due_sites);
      publish(c);
    }

    // Local components that are due.
    if (const std::string e = step_due(t); !e.empty()) return stop_all(local_failure(e, tick, 0, t, due_sites), true);
    // Remote sites that were due.
    if (const std::string e = await_sites(tick, 0, due_sites); !e.empty()) return stop_all(e, e.rfind("stopped", 0) != 0);

    // Rounds of data-triggered steps within the tick: each on the marks of everything written so
    // far in it, until no driving topic has moved and no watchdog is due.
    for (std::uint32_t round = 1; any_data; ++round) {
      collect_marks();
      bool watchdog = false;
      std::vector<std::string> ask;
      for (auto& [name, s] : sites) {
        if (!s.triggers.empty() && advanced(marks_, s.seen, s.triggers)) ask.push_back(name);
      }
      if (ask.empty() && !triggered_pending(tick)) {
        watchdog = true;
        for (const auto& [name, s] : sites) {
          if (s.next_watchdog_ns <= t) ask.push_back(name);
        }
        if (ask.empty() && !watchdog_pending(t, tick)) break;
      }
      for (const auto& name : ask) sites[name].seen = restrict(marks_, sites[name].triggers);
      rounds_.fetch_add(1, std::memory_order_relaxed);
      if (!ask.empty()) {
        system::Clock r = tick_message(tick, round, watchdog, t, ask);
        publish(r);
      }
      if (const std::string e = step_triggered(t, tick, watchdog); !e.empty()) {
        return stop_all(local_failure(e, tick, round, t, ask), true);
      }
      if (const std::string e = await_sites(tick, round, ask); !e.empty()) return stop_all(e, e.rfind("stopped", 0) != 0);
    }
    ticks_.store(tick);
  }
}

}  // namespace devre
