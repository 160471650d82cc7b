// eva bench SUITE.yaml | DIR: a regression benchmark.
//   eva bench (SUITE.yaml | DIR) [--baseline FILE] [--update-baseline]
//       [--tolerance METRIC=ABS ...] [--jobs J]
// DIR stands for DIR/bench.yaml with DIR/baseline.csv. The use case is
// RunBench (eva/app/bench.h); prints what changed. Exit 0 when nothing
// regressed, 1 on a regression, 2 on bad input. --update-baseline writes
// the baseline from this run instead of comparing.
#include "eva/app/bench.h"

#include <cstdio>
#include <iostream>

#include "commands.h"

namespace eva::cli {

void AddBench(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<BenchRequest>();
  auto* cmd = parent->add_subcommand("bench", "Regression benchmark of a suite against a baseline");
  cmd->add_option("target", args->target, "Suite YAML, or a folder with bench.yaml")->required();
  cmd->add_option("--baseline", args->baseline, "Baseline CSV (default: baseline.csv beside)");
  cmd->add_flag("--update-baseline", args->update, "Write the baseline from this run");
  cmd->add_option("--tolerance", args->tolerances, "METRIC=ABS, e.g. flight_time_s=0.2");
  cmd->add_option("--jobs", args->jobs, "Flights in parallel")->capture_default_str();
  cmd->callback([args, exit_code]() {
    BenchRequest request = *args;
    request.on_start = [](const Suite& suite, int flights) {
      std::cerr << "eva bench: " << suite.name << ": " << flights << " flights, "
                << suite.logs.size() << " logs\n";
    };
    const BenchReport report = RunBench(request);
    if (report.updated) {
      std::cerr << "eva bench: wrote the baseline " << report.baseline_path << "\n";
      return;
    }
    std::fputs(report.Text().c_str(), stdout);
    *exit_code = report.regressions > 0 ? 1 : 0;
  });
}

}  // namespace eva::cli
