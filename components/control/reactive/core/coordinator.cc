#include "reactive/coordinator.h"

#include <cmath>
#include <set>

namespace devre::reactive_core {

std::map<std::string, Decision> coordinate(const std::vector<Proposal>& proposals) {
  auto counts = [](const Proposal& p, const std::string& axis) {
    const auto it = p.outputs.find(axis);
    return it != p.outputs.end() && std::isfinite(it->second) && p.activation > 0.0 && p.priority > 0.0;
  };
  std::set<std::string> axes;
  for (const auto& p : proposals) {
    for (const auto& [axis, v] : p.outputs) axes.insert(axis);
  }
  std::map<std::string, Decision> out;
  for (const auto& axis : axes) {
    bool dominated = false;
    for (const auto& p : proposals) dominated = dominated || (p.dominant && counts(p, axis));
    Decision d;
    d.dominated = dominated;
    double sum = 0.0;
    for (const auto& p : proposals) {
      if (!counts(p, axis) || (dominated && !p.dominant)) continue;
      const double w = p.activation * p.priority;
      sum += w * p.outputs.at(axis);
      d.weight += w;
      d.from.push_back(p.behavior);
    }
    if (d.weight <= 0.0) continue;  // nobody controls this axis
    d.value = sum / d.weight;
    out.emplace(axis, std::move(d));
  }
  return out;
}

}  // namespace devre::reactive_core
