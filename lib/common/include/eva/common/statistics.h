// Summary statistics of a sample of values (solve times, flight times,
// errors). Percentiles interpolate linearly between order statistics (the
// "linear" method of NumPy). An empty sample gives zeros and count 0.
#pragma once

#include <vector>

namespace eva {

struct SampleStatistics {
  int count = 0;
  double mean = 0.0, std_dev = 0.0;  // Population standard deviation (as evo's "std").
  double min = 0.0, median = 0.0, p99 = 0.0, max = 0.0;
  double rmse = 0.0;  // sqrt(mean of squares).
};

SampleStatistics ComputeStatistics(std::vector<double> values);
// q in [0, 1]; `sorted` ascending and not empty.
double PercentileOfSorted(const std::vector<double>& sorted, double q);

}  // namespace eva
