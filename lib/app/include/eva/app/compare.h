// Compare: the use case of `eva compare` and Python's eva.compare(): the error
// of a trajectory (an estimate, a plan, a re-flight) against a reference,
// after time association and alignment (trajectory_comparison.h), with the
// result as compare.json, errors.csv and a table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eva/app/log_reading.h"
#include "eva/eval/trajectory_comparison.h"

namespace eva {

struct CompareReport {
  LogRead ref, est;  // Their json() goes into compare.json's "ref" and "est".
  CompareOptions options;
  TrajectoryComparison comparison;

  // compare.json: ref and est (when read from files), association {mode,
  // matched, candidates, max_dt_s, largest_dt_s, offset_s}, alignment
  // {mode, rotation, translation}, position_error_m and speed_error_mps
  // {rmse, mean, median, std, min, max, count}, axis_rmse_m.
  nlohmann::json Json() const;
  // errors.csv: per matched pair, t, t_from_start, error_m, ex, ey, ez,
  // speed_error_mps, ref_x, ref_y, ref_z, x, y, z (the aligned estimate).
  std::string ErrorsCsv() const;
  // The table for a terminal: APE and speed error statistics, the per-axis
  // RMSE, the pairs and the alignment.
  std::string Table() const;
};

// Compares `est` with `ref` (read already: ReadLog, or trajectories given
// with their LogRead's summary empty). Throws eva::Error for invalid
// options, no matched pair (naming both time spans) or a degenerate alignment.
CompareReport Compare(LogRead ref, LogRead est, const CompareOptions& options);

// The files `eva compare --out DIR` writes into `dir` (created):
// compare.json, errors.csv, estimate_aligned.tum (evo reads it).
std::vector<std::string> CompareFileNames();
void WriteCompareDirectory(const std::string& dir, const CompareReport& report, bool overwrite);

}  // namespace eva
