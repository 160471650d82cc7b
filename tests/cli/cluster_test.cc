// eva ablate --slurm on a real Slurm cluster of one node, started for this
// test by scripts/slurm/local_cluster.sh (Debian's slurm-wlm and munge, from
// scripts/setup.sh; needs root): the array job and its merge against a
// single-process run of the same suite, a task cancelled mid-run and
// resubmitted with the command its script names, the submission eva prints
// for a dry run pasted into bash, a failing task that keeps the merge from
// running, and no daemon left afterwards. The sweeps run from a folder
// named "a b'c $(touch SENTINEL)": its space, quote and command substitution
// must reach Slurm and bash as a name, and nothing may ever create SENTINEL.
// Where the cluster cannot start, the test fails with the daemons' logs.
// ctest label: cluster.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "cli_test_util.h"
#include "eva/eval/run_record.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::RunCommand;
using test::RunEva;
using test::Slurp;
using test::SourcePath;

constexpr char kMissingMapSuite[] = R"(name: broken
seeds: 1
scenarios:
  - {name: lost, map: missing.pcd, start: [-5, 0, 1], goal: [5, 0, 1]}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
)";

std::string g_dir;        // The test's folder.
std::string g_sweeps;     // The sweeps' folder in it, of a hostile name.
std::string g_slurm_env;  // "SLURM_CONF=... " for the clients.
constexpr char kHostileName[] = "a b'c $(touch SENTINEL)";

std::string ClusterScript(const std::string& verb) {
  return "EVA_SLURM_STATE='" + g_dir +
         "/state' EVA_SLURM_PORT=" + std::to_string(20000 + getpid() % 20000) + " '" +
         SourcePath("scripts/slurm/local_cluster.sh") + "' " + verb;
}

// A Slurm client command in the test's folder, or in the sweeps' folder.
CommandResult Slurm(const std::string& command) { return RunCommand(g_dir, g_slurm_env + command); }
CommandResult SlurmInSweeps(const std::string& command) {
  return RunCommand(g_sweeps, g_slurm_env + command);
}

// `command`, as eva printed it for a user to paste, run by bash in the
// sweeps' folder; the id of the last job it submitted ("" on failure).
std::string PastedJob(const std::string& command) {
  const CommandResult r = SlurmInSweeps("bash -c " + test::SingleQuoted(command));
  EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.err;
  std::smatch m;
  std::string id;
  for (auto it = r.out.cbegin(); std::regex_search(it, r.out.cend(), m, std::regex("job (\\d+)"));
       it = m[0].second) {
    id = m[1];
  }
  EXPECT_FALSE(id.empty()) << command << "\n" << r.out;
  return id;
}

// Whether a file named SENTINEL exists anywhere in the test's folder (or
// where the test runs): a name run as a command would have made it.
bool SentinelMade() {
  if (fs::exists("SENTINEL")) return true;
  for (const auto& e : fs::recursive_directory_iterator(g_dir)) {
    if (e.path().filename() == "SENTINEL") return true;
  }
  return false;
}

class LocalCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    g_dir = test::ScratchDir("cluster");
    const CommandResult r = RunCommand(g_dir, ClusterScript("start"));
    ASSERT_EQ(r.exit_code, 0) << "the local Slurm cluster did not start:\n" << r.err;
    g_slurm_env = "SLURM_CONF=" + test::SingleQuoted(g_dir + "/state/slurm.conf") + " ";
    g_sweeps = g_dir + "/" + kHostileName;
    fs::create_directories(g_sweeps);
    std::ofstream(g_dir + "/suite.yaml") << test::kTinySuite;
    std::ofstream(g_sweeps + "/suite.yaml") << test::kTinySuite;
    std::ofstream(g_dir + "/broken.yaml") << kMissingMapSuite;
  }
  void TearDown() override {
    // The daemons' PIDs, then stop: none of them may be left.
    std::vector<int> pids;
    for (const char* d : {"munged", "slurmctld", "slurmd"}) {
      std::ifstream in(g_dir + "/state/" + d + ".pid");
      int pid = 0;
      if (in >> pid) pids.push_back(pid);
    }
    const CommandResult r = RunCommand(g_dir, ClusterScript("stop"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(pids.size(), 3u);
    for (int pid : pids) EXPECT_NE(kill(pid, 0), 0) << "daemon " << pid << " still runs";
    EXPECT_NE(RunCommand(g_dir, ClusterScript("status")).exit_code, 0);
  }
};

// Waits until none of `jobs` (array or plain job ids) is queued or running.
void WaitForJobs(const std::vector<std::string>& jobs, double timeout_s = 300) {
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    const CommandResult q = Slurm("squeue -h -o %F");
    ASSERT_EQ(q.exit_code, 0) << q.err;
    bool pending = false;
    std::istringstream lines(q.out);
    for (std::string id; lines >> id;) {
      for (const std::string& j : jobs) pending = pending || id == j;
    }
    if (!pending) return;
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_LT(waited, timeout_s) << "jobs still queued:\n" << Slurm("squeue").out;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

// The array and merge job ids that eva ablate --slurm printed.
std::pair<std::string, std::string> JobIds(const std::string& out) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(out, m, std::regex("array job (\\d+)[^]*merge job (\\d+)"))) << out;
  return {m[1], m[2]};
}

std::string Deterministic(const std::string& path) { return test::DeterministicRuns(path); }

// The single-process run of the suite, once.
const std::string& Reference() {
  static const std::string runs = [] {
    const CommandResult r = RunEva(g_dir, "ablate suite.yaml --jobs 2 --out reference");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Deterministic(g_dir + "/reference/runs.csv");
  }();
  return runs;
}

// One field of `scontrol -o show job ID` (first line).
std::string JobField(const std::string& id, const std::string& field) {
  const std::string out = Slurm("scontrol -o show job " + id).out;
  std::smatch m;
  return std::regex_search(out, m, std::regex(" " + field + "=(\\S+)")) ? m[1].str() : "";
}

TEST(ClusterTest, TheArrayAndItsMergeEqualOneProcess) {
  ASSERT_FALSE(g_slurm_env.empty());
  const CommandResult submitted =
      SlurmInSweeps(test::SingleQuoted(EVA_BINARY) + " ablate suite.yaml --slurm 4 --out swept");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const auto [array, merge] = JobIds(submitted.out);
  EXPECT_NE(submitted.out.find("watch: squeue -j " + array + "," + merge), std::string::npos);
  WaitForJobs({array, merge});
  const std::string swept = g_sweeps + "/swept";
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED") << Slurp(swept + "/slurm/merge.log");
  for (int k = 1; k <= 4; ++k) {
    const std::string shard = swept + "/shard-" + std::to_string(k);
    EXPECT_EQ(ReadRunsCsv(shard + "/runs.csv").size(), 2u) << shard;
    // Each task's log where its #SBATCH --output line says, in the hostile folder.
    EXPECT_NE(Slurp(swept + "/slurm/task-" + std::to_string(k) + ".log")
                  .find("task " + std::to_string(k)),
              std::string::npos);
  }
  EXPECT_EQ(Deterministic(swept + "/merged/runs.csv"), Reference());
  EXPECT_FALSE(SentinelMade());
}

TEST(ClusterTest, TheSubmissionADryRunPrintsRunsAsPasted) {
  const CommandResult dry = SlurmInSweeps(test::SingleQuoted(EVA_BINARY) +
                                          " ablate suite.yaml --slurm 2 --dry-run --out pasted");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  const size_t line = dry.out.find("jid=");
  ASSERT_NE(line, std::string::npos) << dry.out;
  const std::string hint = dry.out.substr(line, dry.out.find('\n', line) - line);
  // Pasted into bash, in the folder the user ran eva in.
  const std::string merge = PastedJob(hint);
  ASSERT_FALSE(merge.empty());
  WaitForJobs({merge});  // It runs after every task of the array.
  EXPECT_EQ(JobField(merge, "JobState"), "COMPLETED")
      << Slurp(g_sweeps + "/pasted/slurm/merge.log");
  EXPECT_EQ(Deterministic(g_sweeps + "/pasted/merged/runs.csv"), Reference());
  EXPECT_FALSE(SentinelMade());
}

TEST(ClusterTest, ACancelledTaskResumesWithoutFlyingItsFinishedFlightsAgain) {
  // Two tasks of four flights each; task 1 is cancelled after its first.
  const CommandResult submitted =
      SlurmInSweeps(test::SingleQuoted(EVA_BINARY) + " ablate suite.yaml --slurm 2 --out resumed");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const auto [array, merge] = JobIds(submitted.out);
  const std::string resumed = g_sweeps + "/resumed";
  const std::string runs = resumed + "/shard-1/runs";
  const auto count = [&] {
    return fs::exists(runs) ? std::distance(fs::directory_iterator(runs), fs::directory_iterator())
                            : 0;
  };
  const auto start = std::chrono::steady_clock::now();
  while (count() == 0) {
    ASSERT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 120)
        << Slurm("squeue").out;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(Slurm("scancel " + array + "_1").exit_code, 0);
  WaitForJobs({array, merge});
  const long done = count();
  ASSERT_GE(done, 1);
  ASSERT_LT(done, 4) << "task 1 finished before it was cancelled: no resume to show";
  EXPECT_FALSE(fs::exists(resumed + "/shard-1/runs.csv"));
  // A cancelled task fails the dependency: the merge did not run.
  EXPECT_EQ(JobField(merge, "JobState"), "CANCELLED");
  EXPECT_FALSE(fs::exists(resumed + "/merged/runs.csv"));
  std::map<std::string, fs::file_time_type> finished;
  for (const auto& e : fs::directory_iterator(runs)) finished[e.path()] = e.last_write_time();

  // Resubmit task 1 with the command the script's header names, pasted into
  // bash, then the merge.
  const std::string script = Slurp(resumed + "/slurm/array.sbatch");
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(script, m, std::regex("Resubmit task K: (sbatch --array=K [^\n]+)")))
      << script;
  const std::string resubmit = std::regex_replace(m[1].str(), std::regex("--array=K"), "--array=1");
  const std::string task = PastedJob(resubmit);
  ASSERT_FALSE(task.empty());
  const CommandResult merge_again = Slurm("sbatch --parsable --dependency=afterok:" + task + " " +
                                          test::SingleQuoted(resumed + "/slurm/merge.sbatch"));
  ASSERT_EQ(merge_again.exit_code, 0) << merge_again.err;
  const std::string merge2 = merge_again.out.substr(0, merge_again.out.find_first_of(";\n"));
  WaitForJobs({task, merge2});
  const std::string log = Slurp(resumed + "/slurm/task-1.log");
  EXPECT_NE(log.find("resuming: " + std::to_string(done) + " already done"), std::string::npos)
      << log;
  for (const auto& [path, time] : finished) {
    EXPECT_EQ(fs::last_write_time(path), time) << path << " was flown again";
  }
  EXPECT_EQ(JobField(merge2, "JobState"), "COMPLETED") << Slurp(resumed + "/slurm/merge.log");
  EXPECT_EQ(Deterministic(resumed + "/merged/runs.csv"), Reference());
  EXPECT_FALSE(SentinelMade());
}

TEST(ClusterTest, AFailingTaskKeepsTheMergeFromRunningAndSlurmSaysWhy) {
  const CommandResult submitted =
      Slurm("'" + std::string(EVA_BINARY) + "' ablate broken.yaml --slurm 2 --out broken");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const auto [array, merge] = JobIds(submitted.out);
  WaitForJobs({array, merge});
  // The tasks failed with eva's exit code for bad input, and said why.
  const std::string tasks = Slurm("scontrol -o show job " + array).out;
  EXPECT_NE(tasks.find("JobState=FAILED"), std::string::npos) << tasks;
  EXPECT_NE(tasks.find("ExitCode=2:0"), std::string::npos) << tasks;
  EXPECT_NE(Slurp(g_dir + "/broken/slurm/task-1.log").find("missing.pcd: no such file"),
            std::string::npos);
  // The merge never ran: Slurm cancelled it for its dependency.
  EXPECT_EQ(JobField(merge, "JobState"), "CANCELLED");
  EXPECT_EQ(JobField(merge, "Reason"), "DependencyNeverSatisfied");
  EXPECT_FALSE(fs::exists(g_dir + "/broken/merged"));
  // sacct, from the job completion log, says the same.
  const CommandResult sacct = Slurm("sacct -c -n -P -o JobID,JobName,State,ExitCode 2>/dev/null");
  EXPECT_NE(sacct.out.find(merge + "|eva-merge|CANCELLED"), std::string::npos) << sacct.out;
  const std::string first_task = JobField(array, "JobId");
  EXPECT_NE(sacct.out.find(first_task + "|eva-ablate|FAILED|2:0"), std::string::npos) << sacct.out;
}

TEST(ClusterTest, BadRequestsExitTwo) {
  CommandResult r = Slurm("'" + std::string(EVA_BINARY) + "' ablate suite.yaml --slurm 0 --out x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--slurm must be at least 1"), std::string::npos) << r.err;
  r = Slurm("'" + std::string(EVA_BINARY) +
            "' ablate suite.yaml --slurm 2 --partition nowhere --out x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("invalid partition specified: nowhere"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(g_dir + "/x"));
  r = RunCommand(g_dir, "env PATH=/nonexistent '" + std::string(EVA_BINARY) +
                            "' ablate suite.yaml --slurm 2 --out x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch is not installed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(g_dir + "/x"));
  // --dry-run writes the scripts, submits nothing, and says how to.
  r = RunCommand(g_dir, "env PATH=/nonexistent '" + std::string(EVA_BINARY) +
                            "' ablate suite.yaml --slurm 3 --dry-run --out dry");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(g_dir + "/dry/slurm/array.sbatch"));
  EXPECT_NE(Slurp(g_dir + "/dry/slurm/array.sbatch").find("#SBATCH --array=1-3"),
            std::string::npos);
  EXPECT_NE(r.out.find("sbatch --dependency=afterok:$jid"), std::string::npos) << r.out;
  // What Slurm cannot take in a log path is refused with a sentence.
  r = RunCommand(g_dir, "env PATH=/nonexistent '" + std::string(EVA_BINARY) +
                            "' ablate suite.yaml --slurm 2 --dry-run --out '50%done'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds '%', which Slurm reads in log paths as a pattern"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(g_dir + "/50%done"));
  r = RunCommand(g_dir, "env PATH=/nonexistent '" + std::string(EVA_BINARY) +
                            "' ablate suite.yaml --slurm 2 --dry-run --out \"$(printf 'a\\nb')\"");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds a line break"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace eva

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new eva::LocalCluster);
  return RUN_ALL_TESTS();
}
