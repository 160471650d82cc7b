#include "eva/eval/run_record.h"

#include <cstdio>
#include <fstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {
namespace {

constexpr const char* kHeader =
    "run_index,scenario,variant,seed,outcome,flight_time_s,path_length_m,mean_speed_mps,"
    "max_speed_mps,min_clearance_m,max_acc_mps2,jerk_integral,tracking_rms_m,tracking_max_m,"
    "mpcc_solve_ms_median,mpcc_solve_ms_p99,mpcc_solve_ms_max,mpcc_solves,replans,"
    "collision_replans,sim_wall_s,lower_bound_s";

FlightOutcome ParseOutcome(const std::string& s, const std::string& where) {
  for (FlightOutcome o : {FlightOutcome::kGoal, FlightOutcome::kCollision, FlightOutcome::kStuck,
                          FlightOutcome::kTimeout, FlightOutcome::kFailure}) {
    if (FlightOutcomeName(o) == s) return o;
  }
  throw Error(where + ": unknown outcome '" + s + "'");
}

}  // namespace

std::string RunCsvHeader() { return kHeader; }

std::string RunCsvRow(const RunRecord& r) {
  const FlightSummary& s = r.summary;
  char row[1024];
  std::snprintf(
      row, sizeof(row),
      "%d,%s,%s,%u,%s,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%d,"
      "%.6g,%.4f",
      r.run_index, r.scenario.c_str(), r.variant.c_str(), r.seed,
      FlightOutcomeName(s.outcome).c_str(), s.flight_time_s, s.path_length_m, s.mean_speed_mps,
      s.max_speed_mps, s.min_clearance_m, s.max_acc_mps2, s.jerk_integral, s.tracking_rms_m,
      s.tracking_max_m, s.mpcc_solve_ms_median, s.mpcc_solve_ms_p99, s.mpcc_solve_ms_max,
      s.mpcc_solves, s.replans, s.collision_replans, s.sim_wall_s, r.lower_bound_s);
  return row;
}

RunRecord ParseRunCsvRow(const std::string& line, const std::string& where) {
  std::vector<std::string> f;
  {
    std::string field;
    for (char c : line) {
      if (c == ',') {
        f.push_back(field);
        field.clear();
      } else if (c != '\r') {
        field += c;
      }
    }
    f.push_back(field);
  }
  if (f.size() != 22) {
    throw Error(where + ": expected 22 fields, found " + std::to_string(f.size()));
  }
  double v[22];
  for (int k : {0, 3, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21}) {
    if (!ParseFiniteNumber(f[k], &v[k])) {
      throw Error(where + ": field " + std::to_string(k + 1) + " '" + f[k] + "' is not a number");
    }
  }
  RunRecord r;
  r.run_index = static_cast<int>(v[0]);
  r.scenario = f[1];
  r.variant = f[2];
  r.seed = static_cast<uint32_t>(v[3]);
  FlightSummary& s = r.summary;
  s.outcome = ParseOutcome(f[4], where);
  s.flight_time_s = v[5];
  s.path_length_m = v[6];
  s.mean_speed_mps = v[7];
  s.max_speed_mps = v[8];
  s.min_clearance_m = v[9];
  s.max_acc_mps2 = v[10];
  s.jerk_integral = v[11];
  s.tracking_rms_m = v[12];
  s.tracking_max_m = v[13];
  s.mpcc_solve_ms_median = v[14];
  s.mpcc_solve_ms_p99 = v[15];
  s.mpcc_solve_ms_max = v[16];
  s.mpcc_solves = static_cast<int>(v[17]);
  s.replans = static_cast<int>(v[18]);
  s.collision_replans = static_cast<int>(v[19]);
  s.sim_wall_s = v[20];
  r.lower_bound_s = v[21];
  return r;
}

std::vector<RunRecord> ReadRunsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    throw Error(path + ":1: not an eva runs.csv (unexpected header)");
  }
  std::vector<RunRecord> records;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    records.push_back(ParseRunCsvRow(line, path + ":" + std::to_string(number)));
  }
  return records;
}

std::string RunsCsv(const std::vector<RunRecord>& records) {
  std::string out = RunCsvHeader() + "\n";
  for (const RunRecord& r : records) out += RunCsvRow(r) + "\n";
  return out;
}

const std::vector<std::string>& RunMetricNames() {
  static const std::vector<std::string> names = {
      "goal",           "collision",      "flight_time_s",   "path_length_m",
      "mean_speed_mps", "max_speed_mps",  "min_clearance_m", "max_acc_mps2",
      "jerk_integral",  "tracking_rms_m", "replans",         "mpcc_solve_ms_median",
      "sim_wall_s"};
  return names;
}

double RunMetric(const RunRecord& r, const std::string& name) {
  const FlightSummary& s = r.summary;
  if (name == "goal") return s.outcome == FlightOutcome::kGoal ? 1.0 : 0.0;
  if (name == "collision") return s.outcome == FlightOutcome::kCollision ? 1.0 : 0.0;
  if (name == "flight_time_s") return s.flight_time_s;
  if (name == "path_length_m") return s.path_length_m;
  if (name == "mean_speed_mps") return s.mean_speed_mps;
  if (name == "max_speed_mps") return s.max_speed_mps;
  if (name == "min_clearance_m") return s.min_clearance_m;
  if (name == "max_acc_mps2") return s.max_acc_mps2;
  if (name == "jerk_integral") return s.jerk_integral;
  if (name == "tracking_rms_m") return s.tracking_rms_m;
  if (name == "replans") return s.replans;
  if (name == "mpcc_solve_ms_median") return s.mpcc_solve_ms_median;
  if (name == "sim_wall_s") return s.sim_wall_s;
  throw Error("unknown metric '" + name + "'");
}

}  // namespace eva
