// Ablate and MergeAblations: the use cases of `eva ablate` and `eva merge`
// (and Python's eva.ablate()): every scenario x variant x seed of a suite
// flown (suite_runner.h), and the results of shards combined.
//
// With an output folder, it holds suite.yaml and job.json (what was asked),
// runs/ (one row per finished flight, written as it finishes), flights/ with
// keep_flights (each flown trajectory with its speed and clearance), and, at
// the end, runs.csv, table.md, table.csv and results.db (suite_results.h).
// Running the same job on the same folder again resumes it (finished flights
// are not flown again) unless `resume` is off; a folder holding another
// job's results is refused unless `force` (which removes eva's files there,
// nothing else).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"

namespace eva {

// Called once before the first flight (record null), then after each.
struct AblateProgress {
  const Suite* suite = nullptr;
  int seeds = 0;                      // Per scenario and variant.
  int done = 0, total = 0;            // Flights finished (resumed ones included), of all.
  bool resuming = false;              // The folder held this job: it is resumed.
  int resumed = 0;                    // Flights found finished there.
  const RunRecord* record = nullptr;  // The one just finished.
  double elapsed_s = 0.0,
         left_s = 0.0;  // Wall time since the start, and an estimate of what is left.
};

struct AblateRequest {
  std::string suite_path;
  std::vector<std::string> variants;  // Empty: all.
  int seeds = 0;                      // 0: the suite's.
  int jobs = 1;                       // Flights in parallel (threads).
  int shard = 1, shards = 1;          // Fly shard K of N of the grid.
  bool keep_flights = false;
  std::string out;  // Empty: no folder.
  bool force = false;
  bool resume = true;
  // The option that replaces results, named in the refusal ("--force").
  std::string force_option = "--force";
  std::function<void(const AblateProgress&)> progress;
};

struct AblateReport {
  Suite suite;
  int resumed = 0;                 // Flights found finished in the folder.
  std::vector<RunRecord> records;  // By run index.
  std::string table;               // table.md (with an output folder).
};

// Throws eva::Error for a suite that does not read, a bad shard, an output
// folder it may not write, or the first eva::Error of a flight.
AblateReport Ablate(const AblateRequest& request);

// "K/N" into (K, N); throws eva::Error naming the text.
void ParseShard(const std::string& text, int* shard, int* shards);

struct MergeReport {
  Suite suite;
  int expected = 0;  // Flights of the whole grid.
  std::vector<RunRecord> records;
  std::string table;
};

// Combines the folders of eva ablate shards into `out`, as one run would have
// written it. Throws eva::Error for a folder that is not a finished eva
// ablate folder, folders of different suites or jobs, a run in two folders,
// or an `out` holding results without `force`.
MergeReport MergeAblations(const std::vector<std::string>& dirs, const std::string& out,
                           bool force);

}  // namespace eva
