// The ablation table: per scenario and variant (in the suite's order), over
// its runs: success and collision rates, flight time mean and std over the
// successful runs, mean speed (mean over runs), max speed (max), min
// clearance (min), and the MPCC solve time (mean of the runs' medians).
#pragma once

#include <string>
#include <vector>

#include "eva/eval/run_record.h"

namespace eva {

struct SuiteTableRow {
  std::string scenario, variant;
  int runs = 0, goals = 0, collisions = 0;
  double success_rate = 0.0, collision_rate = 0.0;
  double flight_time_mean_s = 0.0, flight_time_std_s = 0.0;
  double mean_speed_mps = 0.0, max_speed_mps = 0.0, min_clearance_m = 0.0;
  double solve_ms_median = 0.0;
};

// Rows in order of first appearance in `records` sorted by run index.
std::vector<SuiteTableRow> SummarizeRuns(std::vector<RunRecord> records);
std::string SuiteTableCsv(const std::vector<SuiteTableRow>& rows);
std::string SuiteTableMarkdown(const std::vector<SuiteTableRow>& rows);

}  // namespace eva
