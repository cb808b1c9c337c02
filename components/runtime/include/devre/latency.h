#pragma once
// Reaction times, without DDS: the quantiles of a window of latencies (a component's own in its
// heartbeat, a chain's in `devre latency` and bench_latency), and the pairing of two topics'
// samples by the origin they carry (header.origin_ns: the stamp of the sensor sample a chain
// started from).

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace devre {

struct LatencySummary {
  std::size_t n = 0;
  double p50 = 0.0;  // the median
  double p99 = 0.0;  // the smallest value at or above 99% of the samples
  double max = 0.0;
};

// The p-quantile (0 < p <= 1) of `values` as the nearest rank: the ceil(p n)-th smallest. 0 for none.
// Reorders `values`.
double quantile(std::vector<double>& values, double p);
// n, p50, p99 and max of `values` (reordered).
LatencySummary summarize(std::vector<double>& values);

// Samples of an upstream topic by origin, so that a downstream sample of the same origin gives the
// time between the two: the last `capacity` origins are kept.
class OriginPairs {
 public:
  explicit OriginPairs(std::size_t capacity = 4096) : capacity_(capacity) {}
  // An upstream sample written at `stamp_ns` from the chain that started at `origin_ns`; the
  // first of an origin counts (a later one of the same origin is a repeat, not a reaction).
  void upstream(std::int64_t origin_ns, std::int64_t stamp_ns);
  // A downstream sample: its stamp minus the upstream sample's of the same origin [ns], once per
  // origin (the first downstream sample is the reaction); nullopt when unknown or seen.
  std::optional<std::int64_t> downstream(std::int64_t origin_ns, std::int64_t stamp_ns);

 private:
  std::size_t capacity_;
  std::map<std::int64_t, std::pair<std::int64_t, bool>> by_origin_;  // origin -> (upstream stamp, answered)
};

}  // namespace devre
