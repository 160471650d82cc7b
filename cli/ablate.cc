// eva ablate SUITE.yaml: every scenario x variant x seed of a suite, flown.
//   eva ablate SUITE.yaml [--variants eva,no-easa] [--seeds N] [--jobs J]
//       [--shard K/N] [--plot] --out DIR [--force]
//   eva ablate SUITE.yaml --slurm N [--partition P] [--time T] [--dry-run] ...
//       (a Slurm array job and a merge job: ablate_slurm.h)
//   eva merge DIR... --out DIR [--force]
// DIR holds suite.yaml and job.json (what was asked), runs/ (one row per
// finished flight, written as it finishes), flights/ with --keep-flights
// (each flown trajectory with its speed and clearance), and, at the end, runs.csv,
// table.md, table.csv and results.db (OMPL's benchmark schema, for Planner
// Arena). Running the same job on the same DIR again resumes it: finished
// flights are not flown again. A DIR holding another job's results is
// refused unless --force (which removes eva's files there, nothing else).
// The table goes to stdout, progress to stderr.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ablate_slurm.h"
#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/eval/suite_results.h"
#include "eva/eval/suite_runner.h"
#include "file_text.h"
#include "plots.h"

namespace eva::cli {
namespace {

namespace fs = std::filesystem;

// Removes what eva writes into a results folder, and nothing else.
void RemoveEvaResults(const std::string& dir) {
  for (const std::string& f : SuiteResultFiles()) fs::remove(dir + "/" + f);
  for (const char* f : {"suite.yaml", "job.json"}) fs::remove(dir + "/" + std::string(f));
  fs::remove_all(dir + "/runs");
  fs::remove_all(dir + "/flights");
  fs::remove_all(dir + "/plots");
}

// Writes runs.csv, the tables and the database; prints the table.
void WriteResults(const std::string& dir, const Suite& suite, std::vector<RunRecord> records,
                  bool plot) {
  std::cout << WriteSuiteResults(dir, suite, std::move(records));
  if (plot) RunPlotScript("plot_ablation.py", {dir});
}

// A kept flight: what the speed-over-time plots need.
std::string FlownCsv(const FlightLog& log) {
  std::string out = "t,x,y,z,speed_mps,clearance_m\n";
  char row[160];
  for (size_t i = 0; i < log.flown.size(); ++i) {
    const TrajectorySample& s = log.flown.samples[i];
    std::snprintf(row, sizeof(row), "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f\n", s.t_s, s.position_m.x(),
                  s.position_m.y(), s.position_m.z(), s.velocity_mps.norm(),
                  i < log.clearance_m.size() ? log.clearance_m[i] : 0.0);
    out += row;
  }
  return out;
}

struct AblateArguments {
  std::string suite;
  std::vector<std::string> variants;
  int seeds = 0;  // 0: the suite's.
  int jobs = 1;
  std::string shard = "1/1";
  bool plot = false;
  bool keep_flights = false;
  std::string out;
  bool force = false;
  // --slurm N: the sweep as a Slurm array job (ablate_slurm.h).
  bool slurm = false;
  int slurm_tasks = 0;
  std::string partition, time_limit;
  bool dry_run = false;
};

void RunAblate(const AblateArguments& args) {
  if (args.slurm) {
    if (args.shard != "1/1") throw Error("--shard and --slurm exclude each other (--slurm shards)");
    if (args.plot) throw Error("--plot and --slurm exclude each other (plot the merged folder)");
    SlurmAblateRequest r;
    r.suite = args.suite;
    r.tasks = args.slurm_tasks;
    r.seeds = args.seeds;
    r.variants = args.variants;
    r.cpus_per_task = args.jobs;
    r.keep_flights = args.keep_flights;
    r.partition = args.partition;
    r.time_limit = args.time_limit;
    r.out = args.out;
    r.force = args.force;
    r.dry_run = args.dry_run;
    SubmitAblateToSlurm(r);
    return;
  }
  if (args.dry_run || !args.partition.empty() || !args.time_limit.empty()) {
    throw Error("--dry-run, --partition and --time go with --slurm N");
  }
  const Suite suite = ReadSuite(args.suite);
  int k = 1, n = 1;
  {
    char slash = 0;
    std::istringstream in(args.shard);
    if (!(in >> k >> slash >> n) || slash != '/' || !in.eof()) {
      throw Error("--shard must be K/N, e.g. 2/8 (got '" + args.shard + "')");
    }
  }
  const int seeds = args.seeds > 0 ? args.seeds : suite.seeds;
  const std::vector<SuiteRun> runs = SuiteRuns(suite, seeds, args.variants, k, n);
  nlohmann::json job = {{"seeds", seeds}, {"variants", args.variants}, {"shard", args.shard}};
  const std::string dir = args.out;
  const std::string runs_dir = dir + "/runs";
  bool resume = false;
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw Error(dir + ": exists and is not a folder");
    const bool same_job = fs::exists(dir + "/suite.yaml") && fs::exists(dir + "/job.json") &&
                          FileText(dir + "/suite.yaml") == suite.text &&
                          nlohmann::json::parse(FileText(dir + "/job.json"), nullptr, false) == job;
    if (args.force) {
      RemoveEvaResults(dir);
    } else if (same_job) {
      resume = true;
    } else if (!fs::is_empty(dir)) {
      throw Error(dir +
                  ": already holds other results (pass --force to replace eva's files there)");
    }
  } else {
    CheckOutputDirectory(dir, {}, false);
  }
  CreateOutputDirectory(dir);
  fs::create_directories(runs_dir);
  if (!resume) {
    WriteFileAtomically(dir + "/suite.yaml", false, suite.text);
    WriteFileAtomically(dir + "/job.json", false, job.dump(2) + "\n");
  }
  // Finished runs (resume): one file per run index.
  std::vector<RunRecord> done;
  std::set<int> finished;
  const auto file_of = [](int index) {
    char name[32];
    std::snprintf(name, sizeof(name), "/%06d.csv", index);
    return std::string(name);
  };
  const auto run_file = [&](int index) { return runs_dir + file_of(index); };
  for (const SuiteRun& run : runs) {
    const std::string f = run_file(run.index);
    if (!fs::exists(f)) continue;
    const std::vector<RunRecord> records = ReadRunsCsv(f);
    if (records.size() != 1)
      throw Error(f + ": expected one run, found " + std::to_string(records.size()));
    done.push_back(records.front());
    finished.insert(run.index);
  }
  std::vector<SuiteRun> todo;
  for (const SuiteRun& run : runs) {
    if (finished.count(run.index) == 0) todo.push_back(run);
  }
  std::cerr << "eva ablate: " << suite.name << ": " << runs.size() << " flights ("
            << suite.scenarios.size() << " scenarios, " << suite.variants.size() << " variants, "
            << seeds << " seeds, shard " << args.shard << ")";
  if (resume) std::cerr << ", resuming: " << done.size() << " already done";
  std::cerr << ", " << args.jobs << " job(s)\n";
  const auto start = std::chrono::steady_clock::now();
  size_t count = 0;
  SuiteRunnerOptions options;
  options.jobs = args.jobs;
  options.on_done = [&](const RunRecord& r, const FlightLog& log) {
    if (args.keep_flights) {
      // Written before the run's row: a resumed job never lacks a kept flight.
      fs::create_directories(dir + "/flights");
      WriteFileAtomically(dir + "/flights" + file_of(r.run_index), true, FlownCsv(log));
    }
    WriteFileAtomically(run_file(r.run_index), false, RunCsvHeader() + "\n" + RunCsvRow(r) + "\n");
    ++count;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = elapsed / count * (todo.size() - count);
    std::fprintf(
        stderr,
        "eva ablate: [%zu/%zu] %s %s seed %u: %s %.1f s (elapsed %.0f s, about %.0f s left)\n",
        done.size() + count, runs.size(), r.scenario.c_str(), r.variant.c_str(), r.seed,
        FlightOutcomeName(r.summary.outcome).c_str(), r.summary.flight_time_s, elapsed, left);
  };
  const std::vector<RunRecord> flown = RunSuite(suite, todo, options);
  done.insert(done.end(), flown.begin(), flown.end());
  WriteResults(dir, suite, done, args.plot);
}

struct MergeArguments {
  std::vector<std::string> dirs;
  bool plot = false;
  std::string out;
  bool force = false;
};

void RunMerge(const MergeArguments& args) {
  std::string suite_text;
  nlohmann::json job;
  std::vector<RunRecord> records;
  std::set<int> seen;
  for (const std::string& d : args.dirs) {
    for (const char* f : {"suite.yaml", "job.json", "runs.csv"}) {
      if (!fs::exists(d + "/" + f))
        throw Error(d + ": no " + f + " (not a finished eva ablate folder)");
    }
    const std::string text = FileText(d + "/suite.yaml");
    nlohmann::json j = nlohmann::json::parse(FileText(d + "/job.json"), nullptr, false);
    if (j.is_discarded()) throw Error(d + "/job.json: not valid JSON");
    j.erase("shard");
    if (suite_text.empty()) {
      suite_text = text;
      job = j;
    } else if (text != suite_text || j != job) {
      throw Error(d + ": results of another suite or job than " + args.dirs.front());
    }
    for (const RunRecord& r : ReadRunsCsv(d + "/runs.csv")) {
      if (!seen.insert(r.run_index).second) {
        throw Error(d + "/runs.csv: run " + std::to_string(r.run_index) +
                    " is also in another folder");
      }
      records.push_back(r);
    }
  }
  const std::string dir = args.out;
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!args.force) throw Error(dir + ": already holds results (pass --force to replace them)");
    RemoveEvaResults(dir);
  }
  CheckOutputDirectory(dir, {}, false);
  CreateOutputDirectory(dir);
  // The suite as the shards read it (for names and the database's settings).
  const std::string suite_path = dir + "/suite.yaml";
  WriteFileAtomically(suite_path, false, suite_text);
  job["shard"] = "1/1";
  WriteFileAtomically(dir + "/job.json", false, job.dump(2) + "\n");
  const Suite suite = ReadSuite(suite_path);
  const int expected = static_cast<int>(
      SuiteRuns(suite, job["seeds"].get<int>(), job["variants"].get<std::vector<std::string>>())
          .size());
  std::cerr << "eva merge: " << records.size() << " of " << expected << " flights from "
            << args.dirs.size() << " folders\n";
  if (static_cast<int>(records.size()) != expected) {
    std::cerr << "eva merge: warning: " << expected - static_cast<int>(records.size())
              << " flights are missing (a shard not run or not finished)\n";
  }
  WriteResults(dir, suite, records, args.plot);
}

}  // namespace

void AddAblate(CLI::App* parent) {
  auto args = std::make_shared<AblateArguments>();
  auto* cmd = parent->add_subcommand("ablate", "Fly every scenario x variant x seed of a suite");
  cmd->add_option("suite", args->suite, "Suite YAML")->required();
  cmd->add_option("--variants", args->variants, "Only these variants (comma separated)")
      ->delimiter(',');
  cmd->add_option("--seeds", args->seeds, "Seeds per scenario and variant (default: the suite's)");
  cmd->add_option("--jobs", args->jobs, "Flights in parallel (threads)")->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run slice K of N of the grid (cluster arrays)")
      ->capture_default_str();
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  cmd->add_flag("--keep-flights", args->keep_flights,
                "Keep each flown trajectory (DIR/flights/, t x y z speed clearance)");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Replace eva's results in DIR");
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
