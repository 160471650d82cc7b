// eva ablate SUITE --slurm N: the sweep as a Slurm array job of N tasks and
// a merge job that runs when every task succeeded. In the output folder:
//   slurm/array.sbatch   task K flies shard K/N (eva ablate --shard K/N) into
//                        shard-K/, resuming what that folder already holds;
//   slurm/merge.sbatch   eva merge shard-1 .. shard-N --out merged/;
//   slurm/job.json       what was asked (a different job is refused);
//   slurm/task-K.log, slurm/merge.log  the jobs' output (appended).
// Submits both (sbatch, the merge with --dependency=afterok on the array)
// and returns the job ids; dry_run writes the scripts only. A task
// resubmitted (sbatch --array=K slurm/array.sbatch) resumes its shard.
#pragma once

#include <string>
#include <vector>

namespace eva {

struct SlurmAblateRequest {
  std::string suite;  // The suite file as given.
  int tasks = 0;      // N >= 1.
  int seeds = 0;      // 0: the suite's.
  std::vector<std::string> variants;
  int cpus_per_task = 1;  // eva ablate --jobs in each task.
  bool keep_flights = false;
  std::string partition, time_limit;  // Empty: Slurm's defaults.
  std::string out;
  bool force = false;
  bool dry_run = false;
  std::string eva_executable;  // The `eva` the tasks run (the CLI: itself).
};

struct SlurmSubmission {
  std::string suite_name;
  std::string array_script, merge_script;  // Written.
  std::string array_id, merge_id;          // Empty for a dry run.
  int tasks = 0;
  std::string shard_folders, merged_folder;  // OUT/shard-K, OUT/merged.
  // What to tell the user: for a dry run, the command that submits the
  // scripts; else the job ids, where they write, and how to watch them.
  std::string Text() const;
};

// Throws eva::Error (exit 2) for N < 1, a suite that does not read, sbatch
// missing from PATH (unless dry_run), an output folder holding something
// else, or a submission that Slurm refuses (its message relayed).
SlurmSubmission SubmitAblateToSlurm(const SlurmAblateRequest& request);

}  // namespace eva
