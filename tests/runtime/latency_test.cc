// The reaction-time arithmetic (devre/latency.h): nearest-rank quantiles against a sorted list, and
// the pairing of two topics' samples by origin (the first downstream sample of an origin is its
// reaction; repeats, unknown origins and forgotten ones give nothing).

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "devre/latency.h"

namespace devre {
namespace {

TEST(Quantile, IsTheNearestRankOfTheSortedValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1000.0);
  for (int n : {1, 2, 3, 99, 100, 101, 1000}) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v) x = u(rng);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (double p : {0.01, 0.5, 0.99, 1.0}) {
      std::vector<double> copy = v;
      const auto rank = static_cast<std::size_t>(std::ceil(p * n));  // 1-based
      EXPECT_EQ(quantile(copy, p), sorted[std::max<std::size_t>(rank, 1) - 1]) << "n " << n << " p " << p;
    }
  }
  std::vector<double> none;
  EXPECT_EQ(quantile(none, 0.5), 0.0);
}

TEST(Quantile, SummaryOfOneToAHundred) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);
  std::shuffle(v.begin(), v.end(), std::mt19937(3));
  const LatencySummary s = summarize(v);
  EXPECT_EQ(s.n, 100u);
  EXPECT_EQ(s.p50, 50.0);
  EXPECT_EQ(s.p99, 99.0);
  EXPECT_EQ(s.max, 100.0);
  std::vector<double> empty;
  EXPECT_EQ(summarize(empty).n, 0u);
}

TEST(OriginPairs, TheFirstDownstreamSampleOfAnOriginIsItsReaction) {
  OriginPairs pairs(3);
  pairs.upstream(100, 150);  // a sample of the chain that began at 100, written at 150
  pairs.upstream(100, 170);  // a repeat of the same origin: the first counts
  pairs.upstream(200, 260);
  EXPECT_EQ(pairs.downstream(100, 190), std::optional<std::int64_t>(40));
  EXPECT_EQ(pairs.downstream(100, 195), std::nullopt);  // answered already
  EXPECT_EQ(pairs.downstream(300, 310), std::nullopt);  // never seen upstream
  pairs.upstream(300, 301);
  pairs.upstream(400, 402);
  pairs.upstream(500, 503);  // capacity 3: origin 200 forgotten
  EXPECT_EQ(pairs.downstream(200, 280), std::nullopt);
  EXPECT_EQ(pairs.downstream(500, 510), std::optional<std::int64_t>(7));
}

}  // namespace
}  // namespace devre
