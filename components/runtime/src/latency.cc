#include "devre/latency.h"

#include <algorithm>
#include <cmath>

namespace devre {

double quantile(std::vector<double>& values, double p) {
  if (values.empty()) return 0.0;
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  const auto k = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

LatencySummary summarize(std::vector<double>& values) {
  LatencySummary s;
  s.n = values.size();
  if (values.empty()) return s;
  s.max = *std::max_element(values.begin(), values.end());
  s.p99 = quantile(values, 0.99);
  s.p50 = quantile(values, 0.50);
  return s;
}

void OriginPairs::upstream(std::int64_t origin_ns, std::int64_t stamp_ns) {
  by_origin_.emplace(origin_ns, std::make_pair(stamp_ns, false));
  while (by_origin_.size() > capacity_) by_origin_.erase(by_origin_.begin());
}

std::optional<std::int64_t> OriginPairs::downstream(std::int64_t origin_ns, std::int64_t stamp_ns) {
  const auto it = by_origin_.find(origin_ns);
  if (it == by_origin_.end() || it->second.second) return std::nullopt;
  it->second.second = true;
  return stamp_ns - it->second.first;
}

}  // namespace devre
