// The lockstep follower of the host (host.h): a site that steps its components on the master's
// ticks and acknowledges each with its writers' marks.
#include "devre/runtime/host.h"

#include "devre/runtime/log.h"

#include <algorithm>
#include <set>

#include "host_internal.h"

namespace devre {

using namespace host_detail;  // NOLINT: the lockstep helpers shared with the master

void ComponentHost::lockstep_follower(Wakeup& wake, Reader<system::Clock>& ticks_in,
                                      Writer<system::LockstepAck>& ack_out) {
  const ClockOptions& co = options_.clock;

  auto local_marks = [&] {
    std::vector<system::WriterMark> out;
    for (const auto& slot : slots_) {
      auto m = slot->bus->writer_marks();
      out.insert(out.end(), m.begin(), m.end());
    }
    return out;
  };
  auto next_due = [&] {
    std::int64_t t = kNever;
    for (const auto& slot : slots_) t = std::min(t, slot->next_due_ns);
    return t;
  };
  auto send = [&](system::LockstepPhase phase, std::uint64_t tick, const std::string& error = "", std::uint32_t round = 0) {
    system::LockstepAck a;
    a.phase(phase);
    a.tick(tick);
    a.round(round);
    a.next_due_ns(next_due());
    a.next_watchdog_ns(next_watchdog_ns());
    if (phase == system::LOCKSTEP_READY) {
      for (const auto& slot : slots_) a.components().push_back(slot->config->name);
      std::set<std::string, std::less<>> triggers;
      for (const auto& slot : slots_) {
        if (slot->data) triggers.insert(slot->bus->drive().topics().begin(), slot->bus->drive().topics().end());
      }
      a.triggers({triggers.begin(), triggers.end()});
      Totals t;
      for (const auto& slot : slots_) add_counts(t, slot->bus->endpoint_counts());
      a.endpoints(to_idl(t));
    }
    if (phase == system::LOCKSTEP_MATCHED || phase == system::LOCKSTEP_DONE) a.marks(local_marks());
    a.error(error);
    ack_out.write_stamped(a, clock_->now_ns());
  };
  auto fail = [&](const std::string& why) {
    send(system::LOCKSTEP_FAULT, ticks_.load(), why);
    ack_out.wait_acknowledged(std::chrono::milliseconds(1000));
    finish(true, "lockstep: " + why);
  };
  auto is_master = [](const system::Clock& c) { return c.lockstep() && c.phase() != system::CLOCK_RUNNING; };

  // 1. Say who we are until the master answers with the match.
  const auto startup_deadline = steady::now() + wall(co.startup_timeout_s);
  std::optional<system::Clock> match;
  auto next_ready = steady::now();
  while (!match) {
    if (stop_.load()) return fail("stopped by signal before the start");
    if (steady::now() > startup_deadline) {
      return finish(true, "lockstep: no lockstep master answered within " +
                              std::to_string(static_cast<int>(co.startup_timeout_s)) +
                              " s: start the site that hosts the dynamics engine (or a clock component) with --clock lockstep");
    }
    if (steady::now() >= next_ready) {
      send(system::LOCKSTEP_READY, 0);
      next_ready = steady::now() + std::chrono::milliseconds(50);
    }
    for (auto& c : ticks_in.take()) {
      if (!is_master(c)) continue;
      if (c.phase() == system::CLOCK_MATCH) match = c;
      else if (c.phase() == system::CLOCK_STOP) return finish(c.reason().rfind("fault", 0) == 0, "lockstep: master: " + c.reason());
    }
    wake.wait_until(std::min(next_ready, steady::now() + std::chrono::milliseconds(20)));
  }
  const Totals totals = from_idl(match->endpoints());
  relax_local_topics(totals);
  for (;;) {
    std::string why;
    bool all = true;
    for (const auto& slot : slots_) all = all && slot->bus->endpoints_matched(totals, &why);
    if (all) break;
    if (stop_.load()) return fail("stopped by signal before the start");
    if (steady::now() > startup_deadline) return fail("endpoints never matched: " + why);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  send(system::LOCKSTEP_MATCHED, 0);

  // 2. Ticks.
  const auto timeout = wall(co.timeout_s);
  auto last_heard = steady::now();
  // Until the first tick the master may still be waiting for another site's endpoints to match
  // (with DDS-Security a writer learns of a remote reader only after their handshake): the
  // start-up deadline holds then, the site timeout from the first tick on.
  bool ticked = false;
  for (;;) {
    if (stop_.load()) return fail("stopped by signal at t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s");
    auto got = ticks_in.take();
    if (got.empty()) {
      if (!ticked && steady::now() > startup_deadline) {
        return finish(true, "lockstep: no first tick from the master within the start-up time (" +
                                std::to_string(static_cast<int>(co.startup_timeout_s)) + " s): it died, or a site never matched");
      }
      if (ticked && steady::now() - last_heard > timeout) {
        return finish(true, "lockstep: no tick from the master for " + std::to_string(static_cast<int>(co.timeout_s)) +
                                " s (last t = " + std::to_string(ns_to_s(clock_->now_ns())) + " s): it died or hangs");
      }
      wake.wait_until(steady::now() + std::chrono::milliseconds(50));
      continue;
    }
    last_heard = steady::now();
    for (auto& c : got) {
      if (!is_master(c)) continue;
      if (c.phase() == system::CLOCK_MATCH) {
        send(system::LOCKSTEP_MATCHED, 0);  // the master asked again (another site was late)
        continue;
      }
      if (c.phase() == system::CLOCK_STOP) {
        return finish(c.reason().rfind("fault", 0) == 0, "lockstep: master: " + c.reason());
      }
      ticked = true;
      if (std::find(c.due().begin(), c.due().end(), co.site) == c.due().end()) continue;
      const std::int64_t t = c.scenario_time_ns();
      marks_.clear();
      for (const auto& m : c.marks()) marks_[m.topic()][m.source_id()] = m.seq();
      lockstep_clock_->set_ns(t);
      if (c.round() > 0) {
        // A round of data-triggered steps within the tick (the site may have nothing to do in it).
        if (const std::string e = step_triggered(t, c.tick(), c.watchdog()); !e.empty()) return fail(e);
        send(system::LOCKSTEP_DONE, c.tick(), "", c.round());
        continue;
      }
      bool any = false;
      for (const auto& slot : slots_) any = any || slot->next_due_ns == t;
      if (!any) return fail("tick " + std::to_string(c.tick()) + " at t = " + std::to_string(ns_to_s(t)) +
                            " s names this site but none of its components is due");
      if (const std::string e = step_due(t); !e.empty()) return fail(e);
      ticks_.store(c.tick());
      send(system::LOCKSTEP_DONE, c.tick());
    }
  }
}

}  // namespace devre
