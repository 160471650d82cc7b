// The results of a suite's flights as eva ablate writes them into a folder:
//   runs.csv    one row per flight, by run index (run_record.h);
//   table.csv, table.md  per scenario and variant (suite_table.h);
//   results.db  OMPL's benchmark database, for Planner Arena
//               (ompl_benchmark_db.h).
// Each file is written atomically and replaced if it exists; `dir` must
// exist. Returns the markdown table.
#pragma once

#include <string>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"

namespace eva {

// The files above, by name.
const std::vector<std::string>& SuiteResultFiles();

std::string WriteSuiteResults(const std::string& dir, const Suite& suite,
                              std::vector<RunRecord> records);

}  // namespace eva
