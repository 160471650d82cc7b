#include "eva/app/ablate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/eval/suite_results.h"
#include "eva/eval/suite_runner.h"
#include "file_text.h"

namespace eva {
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

// "/000017.csv": a run's file under runs/ and flights/.
std::string RunFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%06d.csv", index);
  return name;
}

// Prepares `dir` for the job; returns whether it resumes one.
bool PrepareFolder(const AblateRequest& r, const Suite& suite, const nlohmann::json& job) {
  const std::string& dir = r.out;
  bool resume = false;
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw Error(dir + ": exists and is not a folder");
    const bool same_job = fs::exists(dir + "/suite.yaml") && fs::exists(dir + "/job.json") &&
                          FileText(dir + "/suite.yaml") == suite.text &&
                          nlohmann::json::parse(FileText(dir + "/job.json"), nullptr, false) == job;
    bool has_results = false;
    for (const std::string& f : SuiteResultFiles()) has_results |= fs::exists(dir + "/" + f);
    if (r.force) {
      RemoveEvaResults(dir);
    } else if (same_job && r.resume) {
      resume = true;
    } else if (!r.resume && (has_results || fs::exists(dir + "/runs"))) {
      throw Error(dir + ": already holds results (" + r.force_option + " replaces them)");
    } else if (!fs::is_empty(dir)) {
      throw Error(dir + ": already holds other results (pass " + r.force_option +
                  " to replace eva's files there)");
    }
  } else {
    CheckOutputDirectory(dir, {}, false);
  }
  CreateOutputDirectory(dir);
  fs::create_directories(dir + "/runs");
  if (!resume) {
    WriteFileAtomically(dir + "/suite.yaml", false, suite.text);
    WriteFileAtomically(dir + "/job.json", false, job.dump(2) + "\n");
  }
  return resume;
}

}  // namespace

void ParseShard(const std::string& text, int* shard, int* shards) {
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> *shard >> slash >> *shards) || slash != '/' || !in.eof()) {
    throw Error("--shard must be K/N, e.g. 2/8 (got '" + text + "')");
  }
}

AblateReport Ablate(const AblateRequest& r) {
  AblateReport report;
  report.suite = ReadSuite(r.suite_path);
  if (r.jobs < 1) throw Error("--jobs must be at least 1");
  const Suite& suite = report.suite;
  const int seeds = r.seeds > 0 ? r.seeds : suite.seeds;
  const std::vector<SuiteRun> runs = SuiteRuns(suite, seeds, r.variants, r.shard, r.shards);
  const std::string shard = std::to_string(r.shard) + "/" + std::to_string(r.shards);
  const nlohmann::json job = {{"seeds", seeds}, {"variants", r.variants}, {"shard", shard}};
  const bool folder = !r.out.empty();
  const bool resume = folder && PrepareFolder(r, suite, job);
  const std::string runs_dir = r.out + "/runs";
  // Finished runs (resume): one file per run index.
  std::set<int> finished;
  if (resume) {
    for (const SuiteRun& run : runs) {
      const std::string f = runs_dir + RunFileName(run.index);
      if (!fs::exists(f)) continue;
      const std::vector<RunRecord> records = ReadRunsCsv(f);
      if (records.size() != 1)
        throw Error(f + ": expected one run, found " + std::to_string(records.size()));
      report.records.push_back(records.front());
      finished.insert(run.index);
    }
  }
  report.resumed = static_cast<int>(report.records.size());
  std::vector<SuiteRun> todo;
  for (const SuiteRun& run : runs) {
    if (finished.count(run.index) == 0) todo.push_back(run);
  }
  AblateProgress p;
  p.suite = &suite;
  p.seeds = seeds;
  p.total = static_cast<int>(runs.size());
  p.done = p.resumed = report.resumed;
  p.resuming = resume;
  if (r.progress) r.progress(p);
  const auto start = std::chrono::steady_clock::now();
  int count = 0;
  SuiteRunnerOptions options;
  options.jobs = r.jobs;
  options.on_done = [&](const RunRecord& record, const FlightLog& log) {
    if (folder) {
      if (r.keep_flights) {
        // Written before the run's row: a resumed job never lacks a kept flight.
        fs::create_directories(r.out + "/flights");
        WriteFileAtomically(r.out + "/flights" + RunFileName(record.run_index), true,
                            FlownCsv(log));
      }
      WriteFileAtomically(runs_dir + RunFileName(record.run_index), false,
                          RunCsvHeader() + "\n" + RunCsvRow(record) + "\n");
    }
    ++count;
    if (!r.progress) return;
    p.done = report.resumed + count;
    p.record = &record;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    p.left_s = p.elapsed_s / count * (static_cast<double>(todo.size()) - count);
    r.progress(p);
  };
  const std::vector<RunRecord> flown = RunSuite(suite, todo, options);
  report.records.insert(report.records.end(), flown.begin(), flown.end());
  if (folder) report.table = WriteSuiteResults(r.out, suite, report.records);
  std::sort(report.records.begin(), report.records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
  return report;
}

MergeReport MergeAblations(const std::vector<std::string>& dirs, const std::string& out,
                           bool force) {
  std::string suite_text;
  nlohmann::json job;
  MergeReport report;
  std::set<int> seen;
  for (const std::string& d : dirs) {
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
      throw Error(d + ": results of another suite or job than " + dirs.front());
    }
    for (const RunRecord& r : ReadRunsCsv(d + "/runs.csv")) {
      if (!seen.insert(r.run_index).second) {
        throw Error(d + "/runs.csv: run " + std::to_string(r.run_index) +
                    " is also in another folder");
      }
      report.records.push_back(r);
    }
  }
  if (fs::exists(out) && !fs::is_empty(out)) {
    if (!force) throw Error(out + ": already holds results (pass --force to replace them)");
    RemoveEvaResults(out);
  }
  CheckOutputDirectory(out, {}, false);
  CreateOutputDirectory(out);
  // The suite as the shards read it (for names and the database's settings).
  const std::string suite_path = out + "/suite.yaml";
  WriteFileAtomically(suite_path, false, suite_text);
  job["shard"] = "1/1";
  WriteFileAtomically(out + "/job.json", false, job.dump(2) + "\n");
  report.suite = ReadSuite(suite_path);
  report.expected = static_cast<int>(SuiteRuns(report.suite, job["seeds"].get<int>(),
                                               job["variants"].get<std::vector<std::string>>())
                                         .size());
  report.table = WriteSuiteResults(out, report.suite, report.records);
  return report;
}

}  // namespace eva
