// RunRecord: one flight of a suite as one row of runs.csv:
//   run_index, scenario, variant, seed, then the summary fields of eva fly
//   (outcome, flight_time_s, path_length_m, ..., sim_wall_s), then
//   lower_bound_s (flight_time_bound.h; 0 when none could be computed).
// The same format is written per run (a header and one row, for resuming) and
// read back by eva ablate, eva merge and eva bench. Columns are read by name
// (one table of columns, lib/eval/run_record.cc, writes and reads them): a
// file may hold them in any order, and columns of its own besides.
#pragma once

#include <string>
#include <vector>

#include "eva/sim/flight.h"

namespace eva {

struct RunRecord {
  int run_index = 0;
  std::string scenario, variant;
  uint32_t seed = 1;
  FlightSummary summary;
  double lower_bound_s = 0.0;  // The mission's time bound (flight_time_bound.h).
};

std::string RunCsvHeader();
std::string RunCsvRow(const RunRecord& record);
// A whole runs.csv, rows in file order. Throws eva::Error naming the file,
// the line and the column for a missing column or a malformed value.
std::vector<RunRecord> ReadRunsCsv(const std::string& path);
std::string RunsCsv(const std::vector<RunRecord>& records);

// The numeric metrics of a row by name (for tables and regression checks):
// a numeric column's (flight_time_s, path_length_m, ...); "goal" and
// "collision" are 1 or 0. Throws eva::Error for an unknown name.
double RunMetric(const RunRecord& record, const std::string& name);
const std::vector<std::string>& RunMetricNames();

}  // namespace eva
