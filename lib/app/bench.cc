#include "eva/app/bench.h"

#include <cstdio>
#include <filesystem>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "eva/eval/suite_runner.h"
#include "eva/log/trajectory_io.h"

namespace eva {

namespace fs = std::filesystem;

BenchReport RunBench(const BenchRequest& r) {
  std::string suite_path = r.target;
  BenchReport report;
  report.baseline_path = r.baseline;
  if (fs::is_directory(r.target)) {
    suite_path = r.target + "/bench.yaml";
    if (report.baseline_path.empty()) report.baseline_path = r.target + "/baseline.csv";
  } else if (report.baseline_path.empty()) {
    report.baseline_path = (fs::path(r.target).parent_path() / "baseline.csv").string();
  }
  std::map<std::string, Tolerance> tolerances = DefaultTolerances();
  for (const std::string& t : r.tolerances) {
    const auto eq = t.find('=');
    double v = 0.0;
    if (eq == std::string::npos || !ParseFiniteNumber(t.substr(eq + 1), &v) || v < 0.0) {
      throw Error("--tolerance must be METRIC=ABS with ABS >= 0 (got '" + t + "')");
    }
    tolerances[t.substr(0, eq)] = {v, 0.0};
  }
  const Suite suite = ReadSuite(suite_path);
  BenchMetrics baseline;
  if (!r.update) baseline = ReadBenchMetricsCsv(report.baseline_path);
  const std::vector<SuiteRun> runs = SuiteRuns(suite, suite.seeds, {});
  if (r.on_start) r.on_start(suite, static_cast<int>(runs.size()));
  SuiteRunnerOptions options;
  options.jobs = r.jobs;
  BenchMetrics current;
  AddFlightMetrics(RunSuite(suite, runs, options), &current);
  for (const SuiteLog& log : suite.logs) {
    TrajectoryReadOptions o;
    o.format = log.format;
    o.topic = log.topic;
    AddLogMetrics(log.name, ReadTrajectory(log.path, o), &current);
  }
  if (r.update) {
    WriteFileAtomically(report.baseline_path, true, BenchMetricsCsv(current));
    report.updated = true;
    return report;
  }
  report.differences = CompareWithBaseline(current, baseline, tolerances);
  for (const BenchDifference& d : report.differences) report.regressions += d.regression;
  for (const auto& [key, values] : baseline.values) report.metrics += values.size();
  report.keys = baseline.values.size();
  return report;
}

std::string BenchReport::Text() const {
  std::string text;
  char line[512];
  for (const BenchDifference& d : differences) {
    std::snprintf(line, sizeof(line), "%-10s %-40s %-16s %12s -> %-12s %s\n",
                  d.regression ? "REGRESSION" : "changed", d.key.c_str(), d.metric.c_str(),
                  d.baseline.c_str(), d.current.c_str(), d.note.c_str());
    text += line;
  }
  std::snprintf(line, sizeof(line),
                "eva bench: %zu metrics of %zu keys compared with %s: %d regression(s), %zu "
                "change(s) within tolerance\n",
                metrics, keys, baseline_path.c_str(), regressions,
                differences.size() - regressions);
  return text + line;
}

}  // namespace eva
