// Regression benchmarks: the metrics of a suite's flights and logs, kept as a
// baseline file and compared with a new run metric by metric.
//
// Keys: "<scenario>/<variant>/seed<N>" for flights (metrics: outcome,
// flight_time_s, path_length_m, mean_speed_mps, max_speed_mps,
// min_clearance_m, tracking_rms_m, replans) and "log/<name>" for logs
// (samples, duration_s, path_length_m, max_speed_mps). Timing measurements
// are not compared. The baseline is a CSV file "key,metric,value".
// A metric regresses when |current - baseline| > abs + rel |baseline| (its
// tolerance), or when an outcome changes, or when a key or metric of the
// baseline is missing; keys new in the run are reported, not failed.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/log/trajectory.h"

namespace eva {

struct BenchMetrics {
  std::map<std::string, std::map<std::string, std::string>> values;  // Key -> metric -> value.
};

void AddFlightMetrics(const std::vector<RunRecord>& records, BenchMetrics* metrics);
void AddLogMetrics(const std::string& name, const Trajectory& log, BenchMetrics* metrics);

std::string BenchMetricsCsv(const BenchMetrics& metrics);
// Throws eva::Error naming the file and line.
BenchMetrics ReadBenchMetricsCsv(const std::string& path);

struct Tolerance {
  double abs = 0.0, rel = 0.0;
};
// The defaults, by metric name.
std::map<std::string, Tolerance> DefaultTolerances();

struct BenchDifference {
  std::string key, metric, baseline, current;
  bool regression = false;
  std::string note;  // "outside tolerance 0.5 + 0 %", "missing", "new", ...
};

std::vector<BenchDifference> CompareWithBaseline(
    const BenchMetrics& current, const BenchMetrics& baseline,
    const std::map<std::string, Tolerance>& tolerances);

}  // namespace eva
