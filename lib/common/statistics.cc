#include "eva/common/statistics.h"

#include <algorithm>
#include <cmath>

namespace eva {

double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  const double position = q * (static_cast<double>(sorted.size()) - 1.0);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double f = position - static_cast<double>(below);
  return sorted[below] + f * (sorted[above] - sorted[below]);
}

SampleStatistics ComputeStatistics(std::vector<double> values) {
  SampleStatistics s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.count = static_cast<int>(values.size());
  double sum = 0.0, sum_squares = 0.0;
  for (double v : values) {
    sum += v;
    sum_squares += v * v;
  }
  s.mean = sum / s.count;
  double variance = 0.0;
  for (double v : values) variance += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(variance / s.count);
  s.rmse = std::sqrt(sum_squares / s.count);
  s.min = values.front();
  s.max = values.back();
  s.median = PercentileOfSorted(values, 0.5);
  s.p99 = PercentileOfSorted(values, 0.99);
  return s;
}

}  // namespace eva
