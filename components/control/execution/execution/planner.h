#pragma once
// The deliberative layer's planner (paper section 5.2), without DDS: orders the tasks of a
// mission's free block (goto tasks marked `free: true` in the file: "visit these points, in any
// order") to minimise the cost of the remaining path, inserts new tasks into that block, and
// re-plans when a task fails by taking it out.
//
// Cost (metres): the length of the straight legs from the vehicle's position through each
// remaining task's point in order (a task without a point is where the one before it left the
// vehicle), plus `penalty_m` for every leg that crosses the world's terrain at the depth of
// travel (the deeper end of the leg, plus `clearance_m`), so that a leg through the pier or a
// shoal costs as much as a long way round. The free block's order is the exact optimum (dynamic
// programming over subsets, Held-Karp: n^2 2^n, n <= kMaxFree), between the fixed point before
// the block and the fixed task after it.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "execution/mission.h"

namespace devre::execution_core {

struct Point3 {
  double x_m = 0, y_m = 0, depth_m = 0;
};

struct CostModel {
  double penalty_m = 1000.0;
  double clearance_m = 1.0;
  // The bottom's depth at (x, y) (negative above the surface: land, the pier); none: no world.
  std::function<std::optional<double>(double, double)> bottom_m;
  double leg(const Point3& a, const Point3& b) const;  // length plus penalty
};

inline constexpr std::size_t kMaxFree = 12;

// The cost of running `tasks` in order from `from`.
double plan_cost(const std::vector<Task>& tasks, const Point3& from, const CostModel& cost);

struct Replan {
  Mission mission;     // revision + 1, transitions re-linked
  double cost_m = 0;   // of the remaining tasks from the vehicle's position
  std::string reason;  // what changed and why
};

// The remaining plan from `current` (the task in force: it stays first) at `from`, with the free
// block in its best order. `added`, if any, is put into the free block (it becomes free).
// `failed`, if any, is taken out of the plan (its predecessor then goes to its successor).
// Throws std::invalid_argument for more than kMaxFree free tasks.
Replan replan(const Mission& mission, const std::string& current, const Point3& from, const CostModel& cost,
              const std::optional<Task>& added = std::nullopt, const std::optional<std::string>& failed = std::nullopt);

}  // namespace devre::execution_core
