// The results of a suite as an SQLite database in OMPL's benchmark schema
// (tables experiments, plannerConfigs, enums, runs, progress), so that
// Planner Arena (plannerarena.org, or `plannerarena` locally) plots them:
// one experiment per scenario, one planner configuration per variant (its
// settings: the variant's configuration YAML), one run per flight with the
// columns time (flight time, s), memory (0), solved (goal reached), status
// (an enum: goal, collision, stuck, timeout, failure) and eva's metrics
// (path_length, mean_speed, max_speed, min_clearance, jerk_integral,
// tracking_rmse, mpcc_solve_median_ms, replans, seed, sim_wall_time).
#pragma once

#include <string>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"

namespace eva {

// Writes a new database at `path` (which must not exist). Throws eva::Error.
void WriteOmplBenchmarkDatabase(const std::string& path, const Suite& suite,
                                const std::vector<RunRecord>& records);

}  // namespace eva
