// The ablation table: per scenario and variant (in the suite's order), over
// its runs: success and collision rates, flight time mean and std over the
// successful runs, mean speed (mean over runs), max speed (max), min
// clearance (min), the planner's solve time (mean of the runs' medians), the
// flight time as a ratio to the mission's lower bound (mean over the
// successful runs with a bound) and, when the suite gives them, the paper's
// published flight times.
#pragma once

#include <string>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"

namespace eva {

struct SuiteTableRow {
  std::string scenario, variant;
  int runs = 0, goals = 0, collisions = 0;
  double success_rate = 0.0, collision_rate = 0.0;
  double flight_time_mean_s = 0.0, flight_time_std_s = 0.0;
  double mean_speed_mps = 0.0, max_speed_mps = 0.0, min_clearance_m = 0.0;
  double solve_ms_median = 0.0;
  double lower_bound_mean_s = 0.0;   // Over the runs with a bound; 0: none.
  double time_ratio_mean = 0.0;      // flight time / bound; 0: none.
  double paper_flight_time_s = 0.0;  // 0: not given.
};

// Rows in order of first appearance in `records` sorted by run index.
// With `suite`, the rows carry its scenarios' paper_flight_time_s.
std::vector<SuiteTableRow> SummarizeRuns(std::vector<RunRecord> records,
                                         const Suite* suite = nullptr);
std::string SuiteTableCsv(const std::vector<SuiteTableRow>& rows);
std::string SuiteTableMarkdown(const std::vector<SuiteTableRow>& rows);

}  // namespace eva
