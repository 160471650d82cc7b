// RunBench: the use case of `eva bench`, a regression benchmark. Flies a
// suite (its seeds), reads its logs, and compares every metric with a
// baseline within per-metric tolerances (bench_baseline.h), or writes the
// baseline from this run.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eva/eval/bench_baseline.h"
#include "eva/eval/suite.h"

namespace eva {

struct BenchRequest {
  // A suite file, or a folder holding bench.yaml (and baseline.csv).
  std::string target;
  std::string baseline;                 // Empty: baseline.csv beside the suite.
  bool update = false;                  // Write the baseline instead of comparing.
  std::vector<std::string> tolerances;  // "METRIC=ABS", over the defaults.
  int jobs = 1;
  // Called once the suite is read, before flying: the suite and its flights.
  std::function<void(const Suite&, int flights)> on_start;
};

struct BenchReport {
  std::string baseline_path;
  bool updated = false;
  std::vector<BenchDifference> differences;
  int regressions = 0;
  size_t metrics = 0, keys = 0;  // Of the baseline compared with.

  // One line per difference and the verdict.
  std::string Text() const;
};

// Throws eva::Error for a bad tolerance, a suite or baseline that does not
// read, or a flight's or log's error.
BenchReport RunBench(const BenchRequest& request);

}  // namespace eva
