#pragma once
// Sample statistics for tests: mean and the unbiased standard deviation.

#include <cmath>
#include <vector>

namespace devre::test {

struct Stats {
  double mean, sigma;
};

inline Stats stats(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double s2 = 0;
  for (double v : x) s2 += (v - m) * (v - m);
  return {m, std::sqrt(s2 / static_cast<double>(x.size() - 1))};
}

}  // namespace devre::test
