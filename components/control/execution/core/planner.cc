#include "execution/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

namespace devre::execution_core {
namespace {

// The point a task leaves the vehicle at, given where it was.
Point3 after(const Task& t, const Point3& before) {
  Point3 p = before;
  if (std::isfinite(t.x_m) && std::isfinite(t.y_m)) p.x_m = t.x_m, p.y_m = t.y_m;
  if (std::isfinite(t.depth_m)) p.depth_m = t.depth_m;
  if (t.kind == TaskKind::kSurface) p.depth_m = 0.0;
  return p;
}

// The chain of task ids from `first` along the done transitions, and where it ends.
std::vector<std::string> chain_from(const Mission& m, const std::string& first, std::string* tail) {
  std::vector<std::string> ids;
  std::set<std::string> seen;
  std::string id = first;
  while (const Task* t = m.find(id)) {
    if (!seen.insert(id).second) break;  // a loop: the chain ends where it closes
    ids.push_back(id);
    id = t->on_done;
  }
  *tail = id;
  return ids;
}

}  // namespace

double CostModel::leg(const Point3& a, const Point3& b) const {
  const double length = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
  if (!bottom_m || length < 1e-9) return length;
  const double depth = std::max(a.depth_m, b.depth_m) + clearance_m;
  const int n = std::max(1, static_cast<int>(std::ceil(length / 0.5)));
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    const auto bottom = bottom_m(a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m));
    if (bottom && *bottom < depth) return length + penalty_m;
  }
  return length;
}

double plan_cost(const std::vector<Task>& tasks, const Point3& from, const CostModel& cost) {
  double total = 0.0;
  Point3 at = from;
  for (const auto& t : tasks) {
    const Point3 next = after(t, at);
    total += cost.leg(at, next);
    at = next;
  }
  return total;
}

namespace {

// The best order of `run` (free gotos) between `start` and, if given, `end`: Held-Karp.
std::vector<Task> best_order(const std::vector<Task>& run, const Point3& start, const std::optional<Point3>& end,
                             const CostModel& cost) {
  const std::size_t n = run.size();
  if (n <= 1) return run;
  if (n > kMaxFree) throw std::invalid_argument("more than " + std::to_string(kMaxFree) + " free tasks in a run");
  std::vector<Point3> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = after(run[i], start);  // a goto's point is its own
  const std::size_t full = (std::size_t{1} << n) - 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> best((full + 1) * n, kInf);
  std::vector<int> prev((full + 1) * n, -1);
  for (std::size_t i = 0; i < n; ++i) best[(std::size_t{1} << i) * n + i] = cost.leg(start, p[i]);
  for (std::size_t set = 1; set <= full; ++set) {
    for (std::size_t last = 0; last < n; ++last) {
      const double here = best[set * n + last];
      if (!(set >> last & 1) || here == kInf) continue;
      for (std::size_t next = 0; next < n; ++next) {
        if (set >> next & 1) continue;
        const std::size_t to = set | (std::size_t{1} << next);
        const double c = here + cost.leg(p[last], p[next]);
        if (c < best[to * n + next]) {
          best[to * n + next] = c;
          prev[to * n + next] = static_cast<int>(last);
        }
      }
    }
  }
  std::size_t last = 0;
  double total = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = best[full * n + i] + (end ? cost.leg(p[i], *end) : 0.0);
    if (c < total) total = c, last = i;
  }
  std::vector<Task> order;
  std::size_t set = full;
  for (int i = static_cast<int>(last); i >= 0;) {
    order.push_back(run[static_cast<std::size_t>(i)]);
    const int before = prev[set * n + static_cast<std::size_t>(i)];
    set &= ~(std::size_t{1} << i);
    i = before;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace

Replan replan(const Mission& mission, const std::string& current, const Point3& from, const CostModel& cost,
              const std::optional<Task>& added, const std::optional<std::string>& failed) {
  Replan out;
  out.mission = mission;
  Mission& m = out.mission;
  std::string tail;
  std::vector<std::string> ids = chain_from(mission, mission.find(current) ? current : mission.start, &tail);
  std::vector<Task> chain;
  for (const auto& id : ids) chain.push_back(*mission.find(id));
  std::vector<std::string> why;
  if (failed && mission.find(*failed)) {  // take it out: whatever led to it now leads past it
    const std::string past = mission.find(*failed)->on_done;
    for (auto& t : m.tasks) {
      for (std::string* to : {&t.on_done, &t.on_failed, &t.on_timeout}) {
        if (*to == *failed) *to = past;
      }
    }
    chain.erase(std::remove_if(chain.begin(), chain.end(), [&](const Task& t) { return t.id == *failed; }), chain.end());
    for (auto& t : chain) t = *m.find(t.id);  // with the transitions re-linked
    why.push_back("skipped " + *failed + " (failed)");
  }
  if (added) {
    Task t = *added;
    t.free = true;
    why.push_back("added " + t.id);
    // Into the first run of free tasks after the current one; with none, at the cheapest place.
    const auto first_free = std::find_if(chain.begin() + (chain.empty() ? 0 : 1), chain.end(), [](const Task& x) { return x.free; });
    if (first_free != chain.end()) {
      chain.insert(first_free, t);
    } else {
      std::size_t best_at = chain.size();
      double best_cost = std::numeric_limits<double>::infinity();
      for (std::size_t at = chain.empty() ? 0 : 1; at <= chain.size(); ++at) {
        auto trial = chain;
        trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(at), t);
        const double c = plan_cost(trial, from, cost);
        if (c < best_cost) best_cost = c, best_at = at;
      }
      chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(best_at), t);
    }
  }
  // Each run of free tasks after the current one in its best order.
  Point3 at = from;
  for (std::size_t i = 0; i < chain.size();) {
    if (i == 0 || !chain[i].free) {
      at = after(chain[i], at);
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < chain.size() && chain[j].free) ++j;
    const std::vector<Task> run(chain.begin() + static_cast<std::ptrdiff_t>(i), chain.begin() + static_cast<std::ptrdiff_t>(j));
    std::optional<Point3> end;
    if (j < chain.size() && std::isfinite(chain[j].x_m)) end = after(chain[j], at);
    const auto order = best_order(run, at, end, cost);
    std::copy(order.begin(), order.end(), chain.begin() + static_cast<std::ptrdiff_t>(i));
    for (std::size_t k = i; k < j; ++k) at = after(chain[k], at);
    i = j;
  }
  // Re-link: the chain in this order, ending where it ended; free tasks skip to their successor.
  m.tasks.erase(std::remove_if(m.tasks.begin(), m.tasks.end(), [&](const Task& t) { return failed && t.id == *failed; }),
                m.tasks.end());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    Task& c = chain[i];
    c.on_done = i + 1 < chain.size() ? chain[i + 1].id : tail;
    if (c.free) c.on_failed = c.on_timeout = c.on_done;
    if (failed) {
      if (c.on_failed == *failed) c.on_failed = c.on_done;
      if (c.on_timeout == *failed) c.on_timeout = c.on_done;
    }
    auto it = std::find_if(m.tasks.begin(), m.tasks.end(), [&](const Task& t) { return t.id == c.id; });
    if (it == m.tasks.end()) m.tasks.push_back(c);
    else *it = c;
  }
  if (failed && m.start == *failed && !chain.empty()) m.start = chain.front().id;
  ++m.revision;
  out.cost_m = plan_cost(chain, from, cost);
  std::string order;
  for (const auto& c : chain) order += (order.empty() ? "" : " -> ") + c.id;
  why.push_back("order " + order);
  for (const auto& w : why) out.reason += (out.reason.empty() ? "" : "; ") + w;
  char buf[64];
  std::snprintf(buf, sizeof buf, " (cost %.1f m)", out.cost_m);
  out.reason += buf;
  return out;
}

}  // namespace devre::execution_core
