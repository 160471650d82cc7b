// eva bench SUITE.yaml | DIR: a regression benchmark.
//   eva bench (SUITE.yaml | DIR) [--baseline FILE] [--update-baseline]
//       [--tolerance METRIC=ABS ...] [--jobs J]
// DIR stands for DIR/bench.yaml with DIR/baseline.csv. Flies the suite (its
// seeds), reads its logs, and compares every metric with the baseline
// (bench_baseline.h); prints what changed. Exit 0 when nothing regressed, 1 on
// a regression, 2 on bad input. --update-baseline writes the baseline from
// this run instead of comparing.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "eva/eval/bench_baseline.h"
#include "eva/eval/suite_runner.h"
#include "eva/log/trajectory_io.h"

namespace eva::cli {
namespace {

namespace fs = std::filesystem;

struct BenchArguments {
  std::string target;
  std::string baseline;
  bool update = false;
  std::vector<std::string> tolerances;
  int jobs = 1;
};

int Run(const BenchArguments& args) {
  std::string suite_path = args.target, baseline_path = args.baseline;
  if (fs::is_directory(args.target)) {
    suite_path = args.target + "/bench.yaml";
    if (baseline_path.empty()) baseline_path = args.target + "/baseline.csv";
  } else if (baseline_path.empty()) {
    baseline_path = (fs::path(args.target).parent_path() / "baseline.csv").string();
  }
  std::map<std::string, Tolerance> tolerances = DefaultTolerances();
  for (const std::string& t : args.tolerances) {
    const auto eq = t.find('=');
    double v = 0.0;
    if (eq == std::string::npos || !ParseFiniteNumber(t.substr(eq + 1), &v) || v < 0.0) {
      throw Error("--tolerance must be METRIC=ABS with ABS >= 0 (got '" + t + "')");
    }
    tolerances[t.substr(0, eq)] = {v, 0.0};
  }
  const Suite suite = ReadSuite(suite_path);
  BenchMetrics baseline;
  if (!args.update) baseline = ReadBenchMetricsCsv(baseline_path);
  const std::vector<SuiteRun> runs = SuiteRuns(suite, suite.seeds, {});
  std::cerr << "eva bench: " << suite.name << ": " << runs.size() << " flights, "
            << suite.logs.size() << " logs\n";
  SuiteRunnerOptions options;
  options.jobs = args.jobs;
  BenchMetrics current;
  AddFlightMetrics(RunSuite(suite, runs, options), &current);
  for (const SuiteLog& log : suite.logs) {
    TrajectoryReadOptions o;
    o.format = log.format;
    o.topic = log.topic;
    AddLogMetrics(log.name, ReadTrajectory(log.path, o), &current);
  }
  if (args.update) {
    WriteFileAtomically(baseline_path, true, BenchMetricsCsv(current));
    std::cerr << "eva bench: wrote the baseline " << baseline_path << "\n";
    return 0;
  }
  const std::vector<BenchDifference> diffs = CompareWithBaseline(current, baseline, tolerances);
  int regressions = 0;
  for (const BenchDifference& d : diffs) {
    regressions += d.regression;
    std::printf("%-10s %-40s %-16s %12s -> %-12s %s\n", d.regression ? "REGRESSION" : "changed",
                d.key.c_str(), d.metric.c_str(), d.baseline.c_str(), d.current.c_str(),
                d.note.c_str());
  }
  size_t metrics = 0;
  for (const auto& [key, values] : baseline.values) metrics += values.size();
  std::printf(
      "eva bench: %zu metrics of %zu keys compared with %s: %d regression(s), %zu change(s) within "
      "tolerance\n",
      metrics, baseline.values.size(), baseline_path.c_str(), regressions,
      diffs.size() - regressions);
  return regressions > 0 ? 1 : 0;
}

}  // namespace

void AddBench(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<BenchArguments>();
  auto* cmd = parent->add_subcommand("bench", "Regression benchmark of a suite against a baseline");
  cmd->add_option("target", args->target, "Suite YAML, or a folder with bench.yaml")->required();
  cmd->add_option("--baseline", args->baseline, "Baseline CSV (default: baseline.csv beside)");
  cmd->add_flag("--update-baseline", args->update, "Write the baseline from this run");
  cmd->add_option("--tolerance", args->tolerances, "METRIC=ABS, e.g. flight_time_s=0.2");
  cmd->add_option("--jobs", args->jobs, "Flights in parallel")->capture_default_str();
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
