// eva ablate SUITE.yaml: every scenario x variant x seed of a suite, flown.
//   eva ablate SUITE.yaml [--variants eva,no-easa] [--seeds N] [--jobs J]
//       [--shard K/N] [--plot] --out DIR [--force]
//   eva ablate SUITE.yaml --slurm N [--partition P] [--time T] [--dry-run] ...
//       (a Slurm array job and a merge job: eva/app/ablate_slurm.h)
//   eva merge DIR... --out DIR [--force]
// The use cases are Ablate and MergeAblations (eva/app/ablate.h): the
// folder, resuming, the tables. The table goes to stdout, progress to stderr.
#include "eva/app/ablate.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "eva/app/ablate_slurm.h"
#include "eva/common/error.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct AblateArguments {
  AblateRequest request;
  std::string shard = "1/1";
  bool plot = false;
  // --slurm N: the sweep as a Slurm array job (ablate_slurm.h).
  bool slurm = false;
  int slurm_tasks = 0;
  std::string partition, time_limit;
  bool dry_run = false;
};

void PrintProgress(const AblateProgress& p, const std::string& shard, int jobs) {
  if (p.record == nullptr) {
    std::cerr << "eva ablate: " << p.suite->name << ": " << p.total << " flights ("
              << p.suite->scenarios.size() << " scenarios, " << p.suite->variants.size()
              << " variants, " << p.seeds << " seeds, shard " << shard << ")";
    if (p.resuming) std::cerr << ", resuming: " << p.resumed << " already done";
    std::cerr << ", " << jobs << " job(s)\n";
    return;
  }
  const RunRecord& r = *p.record;
  std::fprintf(
      stderr, "eva ablate: [%d/%d] %s %s seed %u: %s %.1f s (elapsed %.0f s, about %.0f s left)\n",
      p.done, p.total, r.scenario.c_str(), r.variant.c_str(), r.seed,
      FlightOutcomeName(r.summary.outcome).c_str(), r.summary.flight_time_s, p.elapsed_s, p.left_s);
}

void SubmitToSlurm(const AblateArguments& args) {
  if (args.shard != "1/1") throw Error("--shard and --slurm exclude each other (--slurm shards)");
  if (args.plot) throw Error("--plot and --slurm exclude each other (plot the merged folder)");
  SlurmAblateRequest r;
  r.suite = args.request.suite_path;
  r.tasks = args.slurm_tasks;
  r.seeds = args.request.seeds;
  r.variants = args.request.variants;
  r.cpus_per_task = args.request.jobs;
  r.keep_flights = args.request.keep_flights;
  r.partition = args.partition;
  r.time_limit = args.time_limit;
  r.out = args.request.out;
  r.force = args.request.force;
  r.dry_run = args.dry_run;
  r.eva_executable = std::filesystem::read_symlink("/proc/self/exe").string();
  const SlurmSubmission s = SubmitAblateToSlurm(r);
  if (args.dry_run) {
    std::cerr << "eva ablate: " << s.suite_name << " as " << s.tasks << " Slurm tasks: wrote "
              << s.array_script << " and " << s.merge_script << " (dry run: nothing submitted)\n";
  }
  std::cout << s.Text();
}

void RunAblate(AblateArguments args) {
  if (args.slurm) return SubmitToSlurm(args);
  if (args.dry_run || !args.partition.empty() || !args.time_limit.empty()) {
    throw Error("--dry-run, --partition and --time go with --slurm N");
  }
  ParseShard(args.shard, &args.request.shard, &args.request.shards);
  const std::string shard = args.shard;
  const int jobs = args.request.jobs;
  args.request.progress = [shard, jobs](const AblateProgress& p) { PrintProgress(p, shard, jobs); };
  const AblateReport report = Ablate(args.request);
  std::cout << report.table;
  if (args.plot) RunPlotScript("plot_ablation.py", {args.request.out});
}

struct MergeArguments {
  std::vector<std::string> dirs;
  bool plot = false;
  std::string out;
  bool force = false;
};

void RunMerge(const MergeArguments& args) {
  const MergeReport report = MergeAblations(args.dirs, args.out, args.force);
  std::cerr << "eva merge: " << report.records.size() << " of " << report.expected
            << " flights from " << args.dirs.size() << " folders\n";
  if (static_cast<int>(report.records.size()) != report.expected) {
    std::cerr << "eva merge: warning: " << report.expected - static_cast<int>(report.records.size())
              << " flights are missing (a shard not run or not finished)\n";
  }
  std::cout << report.table;
  if (args.plot) RunPlotScript("plot_ablation.py", {args.out});
}

}  // namespace

void AddAblate(CLI::App* parent) {
  auto args = std::make_shared<AblateArguments>();
  auto* cmd = parent->add_subcommand("ablate", "Fly every scenario x variant x seed of a suite");
  cmd->add_option("suite", args->request.suite_path, "Suite YAML")->required();
  cmd->add_option("--variants", args->request.variants, "Only these variants (comma separated)")
      ->delimiter(',');
  cmd->add_option("--seeds", args->request.seeds,
                  "Seeds per scenario and variant (default: the suite's)");
  cmd->add_option("--jobs", args->request.jobs, "Flights in parallel (threads)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run slice K of N of the grid (cluster arrays)")
      ->capture_default_str();
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  cmd->add_flag("--keep-flights", args->request.keep_flights,
                "Keep each flown trajectory (DIR/flights/, t x y z speed clearance)");
  cmd->add_option("--out", args->request.out, "Output directory")->required();
  cmd->add_flag("--force", args->request.force, "Replace eva's results in DIR");
  cmd->add_option("--slurm", args->slurm_tasks,
                  "Submit the sweep as a Slurm array of N tasks and a merge job (DIR/slurm/, "
                  "DIR/shard-K/, DIR/merged/); --jobs is each task's CPUs");
  cmd->add_option("--partition", args->partition, "With --slurm: the partition");
  cmd->add_option("--time", args->time_limit,
                  "With --slurm: each job's time limit (e.g. 02:00:00)");
  cmd->add_flag("--dry-run", args->dry_run, "With --slurm: write the job scripts, submit nothing");
  cmd->callback([args, cmd]() {
    args->slurm = cmd->count("--slurm") > 0;
    RunAblate(*args);
  });

  auto margs = std::make_shared<MergeArguments>();
  auto* merge = parent->add_subcommand("merge", "Combine the folders of sharded eva ablate runs");
  merge->add_option("dirs", margs->dirs, "Folders written by eva ablate --shard")->required();
  merge->add_flag("--plot", margs->plot, "Write DIR/plots/ (matplotlib)");
  merge->add_option("--out", margs->out, "Output directory")->required();
  merge->add_flag("--force", margs->force, "Replace results in DIR");
  merge->callback([margs]() { RunMerge(*margs); });
}

}  // namespace eva::cli
