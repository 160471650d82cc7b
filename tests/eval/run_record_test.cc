// runs.csv through its column table: a row written and read back is the same
// record; columns are found by name (any order, extra columns ignored); a
// missing column or a bad value is named with the file, line and column.
#include "eva/eval/run_record.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eva/common/error.h"
#include "test_util.h"

namespace eva {
namespace {

RunRecord Example() {
  RunRecord r;
  r.run_index = 7;
  r.scenario = "forest 0.16";
  r.variant = "no-easa";
  r.seed = 4000000000u;
  r.summary.outcome = FlightOutcome::kCollision;
  r.summary.flight_time_s = 12.345;
  r.summary.path_length_m = 40.5;
  r.summary.min_clearance_m = -0.02;
  r.summary.mpcc_solves = 240;
  r.summary.replans = 6;
  r.summary.collision_replans = 2;
  r.summary.sim_wall_s = 0.75;
  r.lower_bound_s = 9.8765;
  return r;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = test::ScratchDir("run_record") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadRunsCsv(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RunRecordTest, RoundTripsEveryColumn) {
  const RunRecord r = Example();
  const std::vector<RunRecord> back = ReadRunsCsv(Write("runs.csv", RunsCsv({r, r})));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(RunCsvRow(back[1]), RunCsvRow(r));
  EXPECT_EQ(back[0].scenario, "forest 0.16");
  EXPECT_EQ(back[0].seed, 4000000000u);
  EXPECT_EQ(back[0].summary.outcome, FlightOutcome::kCollision);
  EXPECT_DOUBLE_EQ(back[0].summary.flight_time_s, 12.345);
  EXPECT_DOUBLE_EQ(back[0].lower_bound_s, 9.8765);
  EXPECT_EQ(RunMetric(back[0], "collision"), 1.0);
  EXPECT_EQ(RunMetric(back[0], "replans"), 6.0);
  EXPECT_DOUBLE_EQ(RunMetric(back[0], "min_clearance_m"), -0.02);
  EXPECT_THROW(RunMetric(back[0], "speed"), Error);
  // Every metric of the tables is a column or an outcome.
  for (const std::string& name : RunMetricNames()) EXPECT_NO_THROW(RunMetric(back[0], name));
}

TEST(RunRecordTest, ReadsColumnsByNameInAnyOrder) {
  // The columns reversed, with a column of the user's own in front.
  const auto split = [](const std::string& line) {
    std::vector<std::string> f(1);
    for (char c : line) {
      if (c == ',') {
        f.emplace_back();
      } else {
        f.back().push_back(c);
      }
    }
    return f;
  };
  const std::vector<std::string> names = split(RunCsvHeader());
  const std::vector<std::string> values = split(RunCsvRow(Example()));
  std::string header = "note", row = "checked by hand";
  for (size_t i = names.size(); i-- > 0;) {
    header += "," + names[i];
    row += "," + values[i];
  }
  const std::vector<RunRecord> back =
      ReadRunsCsv(Write("reordered.csv", header + "\n" + row + "\n"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(RunCsvRow(back[0]), RunCsvRow(Example()));
}

TEST(RunRecordTest, NamesTheMissingColumnAndTheBadValue) {
  std::string header = RunCsvHeader();
  header.replace(header.find("replans,"), 8, "");
  std::string row = RunCsvRow(Example());
  EXPECT_NE(ErrorOf(Write("missing.csv", header + "\n"))
                .find(":1: not an eva runs.csv: no column 'replans'"),
            std::string::npos);
  row = RunCsvRow(Example());
  row.replace(row.find("12.345"), 6, "12.3x5");
  EXPECT_NE(ErrorOf(Write("bad.csv", RunCsvHeader() + "\n" + row + "\n"))
                .find("bad.csv:2: column 'flight_time_s': '12.3x5' is not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("short.csv", RunCsvHeader() + "\n1,2,3\n"))
                .find("short.csv:2: expected 22 fields"),
            std::string::npos);
  row = RunCsvRow(Example());
  row.replace(row.find("collision"), 9, "crashed");
  EXPECT_NE(ErrorOf(Write("outcome.csv", RunCsvHeader() + "\n" + row + "\n"))
                .find("outcome.csv:2: column 'outcome': unknown outcome 'crashed'"),
            std::string::npos);
}

}  // namespace
}  // namespace eva
