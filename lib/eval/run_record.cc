#include "eva/eval/run_record.h"

#include <cstdio>
#include <fstream>
#include <map>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {
namespace {

// One column of runs.csv: its name, how a record writes it and how a record
// reads it back (`where`: the file and line, for messages). Numeric columns
// also give their value (RunMetric).
struct Column {
  const char* name;
  std::string (*write)(const RunRecord&);
  void (*read)(const std::string& text, const std::string& where, RunRecord*);
  double (*value)(const RunRecord&);  // nullptr for text columns.
};

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

double ReadNumber(const std::string& text, const std::string& where, const char* column) {
  double value = 0.0;
  if (!ParseFiniteNumber(text, &value)) {
    throw Error(where + ": column '" + column + "': '" + text + "' is not a number");
  }
  return value;
}

// A numeric column `name` held at `field` of a record, written with `format`
// (an integer field is written with "%.0f" and read back rounded to its type).
#define EVA_NUMBER_COLUMN(column_name, format, field)                                       \
  Column {                                                                                  \
    column_name, [](const RunRecord& r) { return Format(format, r.field); },                \
        [](const std::string& text, const std::string& where, RunRecord* r) {               \
          r->field = static_cast<decltype(r->field)>(ReadNumber(text, where, column_name)); \
        },                                                                                  \
        [](const RunRecord& r) { return static_cast<double>(r.field); }                     \
  }
#define EVA_TEXT_COLUMN(column_name, field)                                                 \
  Column {                                                                                  \
    column_name, [](const RunRecord& r) { return r.field; },                                \
        [](const std::string& text, const std::string&, RunRecord* r) { r->field = text; }, \
        nullptr                                                                             \
  }

FlightOutcome ParseOutcome(const std::string& s, const std::string& where) {
  for (FlightOutcome o : {FlightOutcome::kGoal, FlightOutcome::kCollision, FlightOutcome::kStuck,
                          FlightOutcome::kTimeout, FlightOutcome::kFailure}) {
    if (FlightOutcomeName(o) == s) return o;
  }
  throw Error(where + ": column 'outcome': unknown outcome '" + s + "'");
}

// The columns in the order eva writes them.
const std::vector<Column>& Columns() {
  static const std::vector<Column> columns = {
      EVA_NUMBER_COLUMN("run_index", "%.0f", run_index),
      EVA_TEXT_COLUMN("scenario", scenario),
      EVA_TEXT_COLUMN("variant", variant),
      EVA_NUMBER_COLUMN("seed", "%.0f", seed),
      Column{"outcome", [](const RunRecord& r) { return FlightOutcomeName(r.summary.outcome); },
             [](const std::string& text, const std::string& where, RunRecord* r) {
               r->summary.outcome = ParseOutcome(text, where);
             },
             nullptr},
      EVA_NUMBER_COLUMN("flight_time_s", "%.3f", summary.flight_time_s),
      EVA_NUMBER_COLUMN("path_length_m", "%.6g", summary.path_length_m),
      EVA_NUMBER_COLUMN("mean_speed_mps", "%.6g", summary.mean_speed_mps),
      EVA_NUMBER_COLUMN("max_speed_mps", "%.6g", summary.max_speed_mps),
      EVA_NUMBER_COLUMN("min_clearance_m", "%.6g", summary.min_clearance_m),
      EVA_NUMBER_COLUMN("max_acc_mps2", "%.6g", summary.max_acc_mps2),
      EVA_NUMBER_COLUMN("jerk_integral", "%.6g", summary.jerk_integral),
      EVA_NUMBER_COLUMN("tracking_rms_m", "%.6g", summary.tracking_rms_m),
      EVA_NUMBER_COLUMN("tracking_max_m", "%.6g", summary.tracking_max_m),
      EVA_NUMBER_COLUMN("mpcc_solve_ms_median", "%.6g", summary.mpcc_solve_ms_median),
      EVA_NUMBER_COLUMN("mpcc_solve_ms_p99", "%.6g", summary.mpcc_solve_ms_p99),
      EVA_NUMBER_COLUMN("mpcc_solve_ms_max", "%.6g", summary.mpcc_solve_ms_max),
      EVA_NUMBER_COLUMN("mpcc_solves", "%.0f", summary.mpcc_solves),
      EVA_NUMBER_COLUMN("replans", "%.0f", summary.replans),
      EVA_NUMBER_COLUMN("collision_replans", "%.0f", summary.collision_replans),
      EVA_NUMBER_COLUMN("sim_wall_s", "%.6g", summary.sim_wall_s),
      EVA_NUMBER_COLUMN("lower_bound_s", "%.4f", lower_bound_s),
  };
  return columns;
}
#undef EVA_NUMBER_COLUMN
#undef EVA_TEXT_COLUMN

// Fields separated by commas only (names may hold spaces); empty fields kept.
std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields(1);
  for (char c : line) {
    if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace

std::string RunCsvHeader() {
  std::string header;
  for (const Column& c : Columns()) header += (header.empty() ? "" : ",") + std::string(c.name);
  return header;
}

std::string RunCsvRow(const RunRecord& r) {
  std::string row;
  for (const Column& c : Columns()) row += (row.empty() ? "" : ",") + c.write(r);
  return row;
}

std::vector<RunRecord> ReadRunsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ":1: empty, not an eva runs.csv");
  // Where each of eva's columns is in this file (other columns are ignored).
  const std::vector<std::string> header = SplitCommas(line);
  std::map<std::string, size_t> index_of;
  for (size_t i = 0; i < header.size(); ++i) index_of.emplace(header[i], i);
  std::vector<size_t> position;
  for (const Column& c : Columns()) {
    const auto found = index_of.find(c.name);
    if (found == index_of.end()) {
      throw Error(path + ":1: not an eva runs.csv: no column '" + c.name +
                  "' (columns: " + RunCsvHeader() + ")");
    }
    position.push_back(found->second);
  }
  std::vector<RunRecord> records;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const std::string where = path + ":" + std::to_string(number);
    const std::vector<std::string> fields = SplitCommas(line);
    if (fields.size() != header.size()) {
      throw Error(where + ": expected " + std::to_string(header.size()) +
                  " fields (as the header), found " + std::to_string(fields.size()));
    }
    RunRecord record;
    for (size_t k = 0; k < Columns().size(); ++k) {
      Columns()[k].read(fields[position[k]], where, &record);
    }
    records.push_back(record);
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
  if (name == "goal") return r.summary.outcome == FlightOutcome::kGoal ? 1.0 : 0.0;
  if (name == "collision") return r.summary.outcome == FlightOutcome::kCollision ? 1.0 : 0.0;
  for (const Column& c : Columns()) {
    if (c.value != nullptr && name == c.name) return c.value(r);
  }
  throw Error("unknown metric '" + name + "'");
}

}  // namespace eva
