#include "eva/app/ablate_slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/shell_quote.h"
#include "eva/eval/suite.h"
#include "file_text.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

// `value` as one argument of an #SBATCH line, as sbatch reads them: in
// double quotes, within which a backslash takes the next character as it is
// (so `"` and `\` are escaped), and ', #, $, ` and spaces stand for
// themselves.
std::string SbatchQuoted(const std::string& value) {
  std::string q = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// The output folder as Slurm can take it: its log paths are on #SBATCH
// lines (no newline) and are filename patterns (% is one's escape).
void CheckSlurmPath(const std::string& out, const std::string& absolute) {
  if (absolute.find_first_of("\n\r") != std::string::npos) {
    throw Error(
        "--slurm: the output folder's path holds a line break, which an #SBATCH line "
        "cannot (choose another --out)");
  }
  if (absolute.find('%') != std::string::npos) {
    throw Error("--slurm: the output folder's path '" + out +
                "' holds '%', which Slurm reads in log paths as a pattern (%j, %a, ...); "
                "choose another --out");
  }
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// Runs `command` (shell syntax), returning its exit status and its output
// (stdout and stderr together).
int Run(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) throw Error("cannot run '" + command + "'");
  output->clear();
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) *output += buffer;
  const int status = pclose(pipe);
  while (!output->empty() && (output->back() == '\n' || output->back() == '\r')) {
    output->pop_back();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Submits `script` with `extra` sbatch options; returns the job id.
std::string Submit(const std::string& script, const std::string& extra, const std::string& what) {
  std::string output;
  const int status = Run("sbatch --parsable " + extra + " " + ShellQuoted(script), &output);
  const std::string id = output.substr(0, output.find(';'));  // "id" or "id;cluster".
  if (status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw Error("Slurm refused the " + what + " (sbatch exit " + std::to_string(status) +
                "): " + output);
  }
  return id;
}

std::string SbatchHeader(const SlurmAblateRequest& r, const std::string& name) {
  std::string h = "#SBATCH --job-name=" + name + "\n#SBATCH --open-mode=append\n";
  if (!r.partition.empty()) h += "#SBATCH --partition=" + r.partition + "\n";
  if (!r.time_limit.empty()) h += "#SBATCH --time=" + r.time_limit + "\n";
  return h;
}

}  // namespace

SlurmSubmission SubmitAblateToSlurm(const SlurmAblateRequest& r) {
  if (r.tasks < 1) {
    throw Error("--slurm must be at least 1 task (got " + std::to_string(r.tasks) + ")");
  }
  if (r.cpus_per_task < 1) throw Error("--jobs must be at least 1");
  if (r.eva_executable.empty())
    throw Error("--slurm: the eva executable the tasks run is not known");
  for (const std::string& value : {r.partition, r.time_limit}) {
    if (value.find_first_of(" \t\n'\"\\$`;") != std::string::npos) {
      throw Error("--partition and --time take one word (got '" + value + "')");
    }
  }
  const Suite suite = ReadSuite(r.suite);  // Bad suites fail here, before anything is written.
  if (!r.dry_run && !OnPath("sbatch")) {
    throw Error(
        "--slurm: sbatch is not installed or not on PATH (Slurm's client, Debian's "
        "slurm-client); --dry-run writes the job scripts without submitting them");
  }
  const fs::path dir = fs::absolute(r.out);
  CheckSlurmPath(r.out, dir.string());
  const fs::path slurm = dir / "slurm";
  const fs::path eva = fs::absolute(r.eva_executable);
  nlohmann::json job = {{"suite", fs::absolute(r.suite).string()},
                        {"suite_text", suite.text},
                        {"tasks", r.tasks},
                        {"seeds", r.seeds},
                        {"variants", r.variants},
                        {"cpus_per_task", r.cpus_per_task},
                        {"partition", r.partition},
                        {"time", r.time_limit}};
  const bool existed = fs::exists(dir);
  if (existed) {
    if (!fs::is_directory(dir)) throw Error(r.out + ": exists and is not a folder");
    const bool ours = fs::exists(slurm / "job.json");
    const bool same =
        ours && nlohmann::json::parse(FileText(slurm / "job.json"), nullptr, false) == job;
    if (r.force) {  // eva's files only: slurm/, merged/ and the shard-K folders.
      fs::remove_all(slurm);
      fs::remove_all(dir / "merged");
      for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (e.is_directory() && name.rfind("shard-", 0) == 0 && name.size() > 6 &&
            name.find_first_not_of("0123456789", 6) == std::string::npos) {
          fs::remove_all(e.path());
        }
      }
    } else if (ours && !same) {
      throw Error(r.out + ": holds another Slurm sweep (pass --force to replace eva's files)");
    } else if (!ours && !fs::is_empty(dir)) {
      throw Error(r.out + ": already holds other files (pass --force, or another folder)");
    }
  }
  fs::create_directories(slurm);
  std::string flags;
  if (r.seeds > 0) flags += " --seeds " + std::to_string(r.seeds);
  if (r.keep_flights) flags += " --keep-flights";
  if (!r.variants.empty()) {
    std::string list;
    for (const std::string& v : r.variants) list += (list.empty() ? "" : ",") + v;
    flags += " --variants " + ShellQuoted(list);
  }
  const std::string n = std::to_string(r.tasks);
  const std::string array_script = (slurm / "array.sbatch").string();
  WriteFileAtomically(array_script, true,
                      "#!/bin/bash\n"
                      "# Written by eva ablate --slurm: task K of " +
                          n + " flies shard K/" + n +
                          " of the suite into shard-K/,\n"
                          "# resuming what that folder holds. Resubmit task K: " +
                          ShellCommand({"sbatch", "--array=K", array_script}) + "\n" +
                          SbatchHeader(r, "eva-ablate") + "#SBATCH --array=1-" + n +
                          "\n#SBATCH --cpus-per-task=" + std::to_string(r.cpus_per_task) +
                          "\n#SBATCH --output=" + SbatchQuoted((slurm / "task-%a.log").string()) +
                          "\nset -euo pipefail\nK=${SLURM_ARRAY_TASK_ID:?run as an array job}\n"
                          "echo \"eva ablate --slurm: task $K of " +
                          n +
                          ", job ${SLURM_JOB_ID:-?}\" >&2\n"
                          "exec " +
                          ShellQuoted(eva.string()) + " ablate " +
                          ShellQuoted(fs::absolute(r.suite).string()) + " --shard \"$K/" + n +
                          "\"" + flags + " --jobs " + std::to_string(r.cpus_per_task) + " --out " +
                          ShellQuoted((dir / "shard-").string()) + "\"$K\" > /dev/null\n");
  std::string shards;
  for (int k = 1; k <= r.tasks; ++k)
    shards += " " + ShellQuoted((dir / ("shard-" + std::to_string(k))).string());
  const std::string merge_script = (slurm / "merge.sbatch").string();
  WriteFileAtomically(merge_script, true,
                      "#!/bin/bash\n"
                      "# Written by eva ablate --slurm: merges the shards into merged/ once "
                      "every task succeeded.\n" +
                          SbatchHeader(r, "eva-merge") +
                          "#SBATCH --output=" + SbatchQuoted((slurm / "merge.log").string()) +
                          "\nset -euo pipefail\nexec " + ShellQuoted(eva.string()) + " merge" +
                          shards + " --out " + ShellQuoted((dir / "merged").string()) +
                          " --force > /dev/null\n");
  WriteFileAtomically((slurm / "job.json").string(), true, job.dump(2) + "\n");
  SlurmSubmission submission;
  submission.suite_name = suite.name;
  submission.tasks = r.tasks;
  submission.array_script = array_script;
  submission.merge_script = merge_script;
  submission.shard_folders = (dir / "shard-K").string();
  submission.merged_folder = (dir / "merged").string();
  if (r.dry_run) return submission;
  try {
    submission.array_id = Submit(array_script, "", "array job");
  } catch (const Error&) {
    // Nothing submitted: leave nothing behind either.
    fs::remove_all(slurm);
    if (!existed) fs::remove(dir);
    throw;
  }
  submission.merge_id =
      Submit(merge_script, "--dependency=afterok:" + submission.array_id, "merge job");
  return submission;
}

std::string SlurmSubmission::Text() const {
  // Commands to paste: every word quoted for the shell.
  if (array_id.empty()) {
    return "submit with\n  jid=$(" + ShellCommand({"sbatch", "--parsable", array_script}) +
           ") && sbatch --dependency=afterok:$jid " + ShellQuoted(merge_script) + "\n";
  }
  const std::string ids = array_id + "," + merge_id;
  return "array job " + array_id + " (" + std::to_string(tasks) + " tasks into " + shard_folders +
         ")\nmerge job " + merge_id + " (after every task succeeded, into " + merged_folder +
         ")\nwatch: " + ShellCommand({"squeue", "-j", ids}) +
         "   (afterwards: " + ShellCommand({"sacct", "-j", ids}) + ")\n";
}

}  // namespace eva
