// eva ablate and eva merge through the real binary: the grid, the tables, the
// OMPL database, sharding + merge = one run, threads = one thread, resuming
// an interrupted folder, and the suite's error messages.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.h"
#include "eva/eval/run_record.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

using test::kTinySuite;

std::string Deterministic(const std::string& path) { return test::DeterministicRuns(path); }

int64_t Query(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  int64_t v = -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return v;
}

class CliAblateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs them in parallel.
    dir_ = test::ScratchDir(std::string("cli_ablate_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir_ + "/tiny.yaml") << kTinySuite;
  }
  std::string dir_;
};

TEST_F(CliAblateTest, FliesTheGridAndWritesTablesAndTheOmplDatabase) {
  const auto r = test::RunEva(dir_, "ablate tiny.yaml --out all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[8/8]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("left)"), std::string::npos);
  EXPECT_NE(r.out.find("| gap | no-easa | 2 |"), std::string::npos) << r.out;
  const std::vector<RunRecord> runs = ReadRunsCsv(dir_ + "/all/runs.csv");
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].scenario, "small-forest");
  EXPECT_EQ(runs[7].variant, "no-easa");
  EXPECT_EQ(runs[7].seed, 2u);
  // The paper's claim on this gap: EASA survives; without it the vehicle
  // crashes (9 of 10 seeds measured; seed 1 among them).
  for (const RunRecord& run : runs) {
    if (run.scenario != "gap") continue;
    if (run.variant == "eva") {
      EXPECT_EQ(run.summary.outcome, FlightOutcome::kGoal) << "seed " << run.seed;
    } else if (run.seed == 1) {
      EXPECT_EQ(run.summary.outcome, FlightOutcome::kCollision);
    }
  }
  const std::string table = test::Slurp(dir_ + "/all/table.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);
  EXPECT_NE(table.find("gap,eva,2,1.0000,0.0000"), std::string::npos) << table;
  const std::string db = dir_ + "/all/results.db";
  EXPECT_EQ(Query(db, "SELECT COUNT(*) FROM runs"), 8);
  EXPECT_EQ(Query(db, "SELECT COUNT(*) FROM experiments"), 2);
  EXPECT_EQ(Query(db, "SELECT COUNT(*) FROM plannerConfigs"), 2);
  EXPECT_EQ(Query(db, "SELECT COUNT(*) FROM enums WHERE name = 'status'"), 5);
  EXPECT_EQ(Query(db,
                  "SELECT SUM(solved) FROM runs JOIN plannerConfigs p ON plannerid = p.id "
                  "JOIN experiments e ON experimentid = e.id WHERE p.name = 'eva_no-easa' AND "
                  "e.name = 'gap'"),
            static_cast<int64_t>(runs[7].summary.outcome == FlightOutcome::kGoal));
  EXPECT_EQ(Query(db, "SELECT COUNT(*) FROM progress"), 0);  // The table exists.

  // The same grid with two threads: the same flights.
  ASSERT_EQ(test::RunEva(dir_, "ablate tiny.yaml --jobs 2 --keep-flights --out threads").exit_code,
            0);
  EXPECT_EQ(Deterministic(dir_ + "/threads/runs.csv"), Deterministic(dir_ + "/all/runs.csv"));
  // Kept flights: one row per control period (100 Hz) of each flight.
  const std::string kept = test::Slurp(dir_ + "/threads/flights/000000.csv");
  EXPECT_EQ(kept.substr(0, kept.find('\n')), "t,x,y,z,speed_mps,clearance_m");
  EXPECT_NEAR(std::count(kept.begin(), kept.end(), '\n') - 1, runs[0].summary.flight_time_s / 0.01,
              1.0);

  // Two shards merged: the same runs.csv and tables as one run.
  ASSERT_EQ(test::RunEva(dir_, "ablate tiny.yaml --shard 1/2 --out s1").exit_code, 0);
  ASSERT_EQ(test::RunEva(dir_, "ablate tiny.yaml --shard 2/2 --out s2").exit_code, 0);
  EXPECT_EQ(ReadRunsCsv(dir_ + "/s1/runs.csv").size(), 4u);
  const auto m = test::RunEva(dir_, "merge s1 s2 --out merged");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.err.find("8 of 8 flights"), std::string::npos) << m.err;
  EXPECT_EQ(Deterministic(dir_ + "/merged/runs.csv"), Deterministic(dir_ + "/all/runs.csv"));
  EXPECT_EQ(Query(dir_ + "/merged/results.db", "SELECT COUNT(*) FROM runs"), 8);
  // Merging a shard twice is refused.
  EXPECT_EQ(test::RunEva(dir_, "merge s1 s1 --out twice").exit_code, 2);
}

TEST_F(CliAblateTest, ResumesAnInterruptedFolderWithoutRedoingOrDuplicating) {
  ASSERT_EQ(test::RunEva(dir_, "ablate tiny.yaml --variants eva --out r").exit_code, 0);
  const std::string full = Deterministic(dir_ + "/r/runs.csv");
  // A killed sweep: two flights had finished, the tables were never written.
  for (const char* f : {"runs.csv", "table.md", "table.csv", "results.db"})
    fs::remove(dir_ + "/r/" + f);
  fs::remove(dir_ + "/r/runs/000001.csv");
  fs::remove(dir_ + "/r/runs/000004.csv");
  const auto again = test::RunEva(dir_, "ablate tiny.yaml --variants eva --out r");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("resuming: 2 already done"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("[4/4]"), std::string::npos);
  EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '['), 2);  // Two flights flown.
  EXPECT_EQ(Deterministic(dir_ + "/r/runs.csv"), full);
  // Another job into the same folder is refused; --force starts over.
  const auto other = test::RunEva(dir_, "ablate tiny.yaml --out r");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("already holds other results"), std::string::npos) << other.err;
  std::ofstream(dir_ + "/r/notes.txt") << "mine";
  EXPECT_EQ(test::RunEva(dir_, "ablate tiny.yaml --seeds 1 --force --out r").exit_code, 0);
  EXPECT_EQ(ReadRunsCsv(dir_ + "/r/runs.csv").size(), 4u);
  EXPECT_EQ(test::Slurp(dir_ + "/r/notes.txt"), "mine");  // Not eva's: kept.
}

TEST_F(CliAblateTest, BadSuitesAndOptionsExitTwoNamingTheProblem) {
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir_ + "/" + name) << text;
  };
  write("typo.yaml", "scenarios:\n  - name: a\n    generator: {kind: forest}\n    sensor: range\n");
  write("kind.yaml", "scenarios:\n  - name: a\n    generator: {kind: maze}\n");
  write("both.yaml", "scenarios:\n  - {name: a, generator: {kind: gap}, map: x.pcd}\n");
  write("nomap.yaml", "scenarios:\n  - {name: a, map: x.pcd}\n");
  write("seeds.yaml", "seeds: many\nscenarios:\n  - {name: a, generator: {kind: gap}}\n");
  write("config.yaml",
        "scenarios:\n  - {name: a, generator: {kind: gap}}\nvariants:\n  - name: v\n"
        "    config: {mpcc: {use_easaa: false}}\n");
  write("broken.yaml", "scenarios: [\n");
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"ablate typo.yaml --out x",
            "typo.yaml: field 'scenarios[0].sensor' (line 4): unknown field"},
           {"ablate kind.yaml --out x", "unknown map kind"},
           {"ablate both.yaml --out x", "exactly one of 'generator' and 'map'"},
           {"ablate nomap.yaml --out x", "needs 'start' and 'goal'"},
           {"ablate seeds.yaml --out x", "field 'seeds' (line 1) must be an integer"},
           {"ablate config.yaml --out x", "'mpcc.use_easaa' (line 5): unknown option"},
           {"ablate broken.yaml --out x", "not valid YAML"},
           {"ablate missing.yaml --out x", "missing.yaml: no such file"},
           {"ablate tiny.yaml --variants sddm --out x", "no variant 'sddm'"},
           {"ablate tiny.yaml --shard 3/2 --out x", "--shard"},
           {"ablate tiny.yaml --shard two --out x", "--shard must be K/N"},
           {"merge nothere --out x", "nothere: no suite.yaml"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::RunEva(dir_, c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/x"));
  }
}

}  // namespace
}  // namespace eva
