// The catalogue of bad inputs: the real eva binary on malformed files and
// options across all commands. For each: exit code 2, a message naming the
// file, line or field, no partial output, and nothing that was there before
// overwritten (without --force).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "corrupt_logs.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

struct BadInput {
  std::string name, args, expected;
};

class CliBadInputTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::ScratchDir("cli_bad_input");
    const auto write = [](const std::string& name, const std::string& text) {
      std::ofstream(dir_ + "/" + name, std::ios::binary) << text;
    };
    const std::string pcd_header =
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
        "POINTS 2\nDATA ascii\n";
    write("empty.pcd", "");
    write("badnum.pcd", pcd_header + "1 2 3\n1 x 3\n");
    write("huge.pcd",
          "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\n"
          "HEIGHT 1\nPOINTS 2000000000\nDATA binary\n");
    write("short_start.yaml", "map: f.pcd\nstart: [0, 0]\ngoal: [1, 1, 1]\n");
    write("negres.yaml", "map: f.pcd\nresolution: -0.1\nstart: [0, 0, 0]\ngoal: [1, 1, 1]\n");
    write("empty.bt", "");
    write("bad.obj", "garbage\n");
    write("nan.tum", "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n");
    write("back.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n");
    write("cols.csv", "t,x,y\n0,0,0\n1,1,1\n");
    write("inf.csv", "t,x,y,z\n0,0,0,0\n1,inf,1,1\n2,2,2,2\n");
    write("euroc_bad.csv",
          "#timestamp, p_RS_R_x [m]\n1403715524907143168,0,0,0,1,0,0,0\n1403715524912143168,0,0\n");
    write("trunc.bag", test::Slurp(test::SourcePath("datasets/logs/rotors_waypoint_example.bag"))
                           .substr(0, 100000));
    write("config_type.yaml", "mpcc:\n  max_speed_mps: fast\n");
    write("config_key.yaml", "flight:\n  body_radius: 0.2\n");
    write("config_neg.yaml", "mpcc: {max_jerk_mps3: -8}\n");
    write("suite_field.yaml",
          "scenarios:\n  - name: a\n    generator: {kind: forest, densty: 0.1}\n");
    write("suite_empty.yaml", "scenarios: []\n");
    write("suite_dup.yaml",
          "scenarios:\n  - {name: a, generator: {kind: gap}}\n  - {name: a, generator: {kind: "
          "gap}}\n");
    write("far.tum",
          "0 100 0 1 0 0 0 1\n1 101 0 1 0 0 0 1\n2 102 0 1 0 0 0 1\n"
          "3 103 0 1 0 0 0 1\n4 104 0 1 0 0 0 1\n");
    write("three.tum", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
    write("baseline_bad.csv", "key,metric,value\nonly-two,fields\n");
    ASSERT_EQ(test::RunEva(dir_, "map gen forest --density 0.1 --size 12 5 3 --seed 1 --out f.pcd")
                  .exit_code,
              0);
    // Results that exist and must survive.
    fs::create_directories(dir_ + "/done");
    write("done/summary.json", "precious");
    write("done/compare.json", "precious");
    write("existing.pcd", "precious");
  }
  static std::string dir_;
};
std::string CliBadInputTest::dir_;

TEST_F(CliBadInputTest, EveryCaseExitsTwoNamesTheProblemAndWritesNothing) {
  const std::string lab = test::SourcePath("maps/kr_indoor_lab.pcd");
  const std::string forest70 = test::SourcePath("maps/kr_forest_70.pcd");
  const std::string bag = test::SourcePath("datasets/logs/rotors_waypoint_example.bag");
  std::vector<BadInput> cases = {
      // Maps.
      {"empty PCD", "map info empty.pcd", "empty.pcd: empty file"},
      {"PCD non-number", "map info badnum.pcd", "badnum.pcd:11: 'x' is not a number"},
      {"PCD huge header", "map info huge.pcd", "huge.pcd: PCD data truncated"},
      {"empty OctoMap", "map info empty.bt", "empty.bt: empty file"},
      {"broken mesh", "map info bad.obj", "bad.obj: not a readable mesh"},
      {"unknown map format", "map info f.xyz", "unknown map format '.xyz'"},
      {"scenario short vector", "map info short_start.yaml", "field 'start' (line 2)"},
      {"scenario negative resolution", "map info negres.yaml",
       "field 'resolution' (line 2) must be positive"},
      {"negative resolution", "map info '" + forest70 + "' --resolution -1",
       "resolution must be a positive"},
      {"over the memory budget", "map info '" + forest70 + "' --resolution 0.001",
       "over the memory budget"},
      {"bounds without volume", "map info '" + forest70 + "' --bounds 0 0 0 0 0 0",
       "bounds must be finite and have volume"},
      {"generator density", "map gen forest --density -1 --out x.pcd", "density must be between"},
      {"generator kind", "map gen maze --out x.pcd", "unknown map kind 'maze'"},
      {"map gen over an existing file", "map gen forest --out existing.pcd", "existing.pcd"},
      {"slice height", "map slice '" + lab + "' --z 100 --out x.png",
       "slice height z = 100.000 m lies outside"},
      // Without bounds the grid would grow to hold the start; with them, the
      // start must lie inside.
      {"plan start outside the bounds",
       "plan reference --map '" + lab +
           "' --bounds -4 -8 0 4 8 3 --start 1000 0 0 --goal 1 1 1 "
           "--out x",
       "start (1000, 0, 0) lies outside the map"},
      // Flights.
      {"fly NaN goal", "fly --map '" + lab + "' --start 1 1 1 --goal 2 2 nan --out x",
       "--goal must be three finite numbers"},
      {"fly config type", "fly f.yaml --config config_type.yaml --out x",
       "config_type.yaml: field 'mpcc.max_speed_mps' (line 2) must be a number"},
      {"fly config key", "fly f.yaml --config config_key.yaml --out x",
       "field 'flight.body_radius' (line 2): unknown option"},
      {"fly config limit", "fly f.yaml --config config_neg.yaml --out x",
       "limits must be positive"},
      {"fly negative time", "fly f.yaml --max-time -3 --out x", "time limits must be positive"},
      {"fly into existing results", "fly f.yaml --out done", "done/summary.json: already exists"},
      {"fly unwritable output", "fly f.yaml --out /proc/eva_x", "/proc"},
      // Logs.
      {"TUM NaN", "compare nan.tum nan.tum --out x",
       "nan.tum:2: field 2 'nan' is not a finite number"},
      {"TUM stamp going back", "compare back.tum back.tum --out x",
       "back.tum:3: decreasing time stamp"},
      {"CSV missing column", "compare cols.csv cols.csv --out x",
       "cols.csv:1: the header has no column 'z'"},
      {"CSV infinity", "compare inf.csv inf.csv --out x",
       "inf.csv:3: field 2 'inf' is not a finite number"},
      {"EuRoC short row", "compare euroc_bad.csv euroc_bad.csv --out x",
       "euroc_bad.csv:3: expected 8 fields"},
      {"truncated bag", "compare trunc.bag trunc.bag --out x", "trunc.bag"},
      {"bag missing topic", "compare '" + bag + "' '" + bag + "' --ref-topic /vicon --out x",
       "no topic '/vicon'"},
      {"log too short to derive velocities", "compare three.tum three.tum --out x",
       "three.tum: differentiator: 3 samples"},
      {"log format unknown", "compare empty.pcd empty.pcd --out x", "cannot tell the log format"},
      {"compare into existing results", "compare nan.tum nan.tum --skip-bad-rows --out done",
       "done/compare.json: already exists"},
      // Suites and benchmarks.
      {"suite unknown field", "ablate suite_field.yaml --out x",
       "field 'scenarios[0].generator.densty' (line 3): unknown field"},
      {"suite no scenarios", "ablate suite_empty.yaml --out x",
       "field 'scenarios' (line 1) must be a non-empty list"},
      {"suite duplicate names", "ablate suite_dup.yaml --out x", "the name 'a' appears twice"},
      {"ablate bad jobs", "ablate suite_dup.yaml --jobs 0 --out x", "appears twice"},
      {"bench bad baseline",
       "bench '" + test::SourcePath("datasets/regression/bench.yaml") +
           "' --baseline baseline_bad.csv",
       "baseline_bad.csv:2: expected key,metric,value"},
      {"bench missing", "bench nothere", "nothere: no such file"},
      {"replan log outside", "replan --map f.yaml --log far.tum --out x",
       "far.tum: the log leaves the map's bounds: sample 1 at (100.00, 0.00, 1.00)"},
  };
  ASSERT_GE(cases.size(), 30u);
  // Logs from PX4 and ROS 2 with the defects real files have (corrupt_logs.h).
  const std::vector<test::CorruptLog> logs = test::WriteCorruptLogs(dir_);
  ASSERT_EQ(logs.size(), 12u);
  for (const test::CorruptLog& log : logs) {
    cases.push_back({log.name,
                     "compare '" + log.path + "' '" + log.path + "' --ref-topic '" + log.topic +
                         "' --est-topic '" + log.topic + "' --out x",
                     log.expected});
    if (log.whole_file) {
      cases.push_back({log.name + " (log info)", "log info '" + log.path + "'", log.expected});
    }
  }
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name + ": eva " + c.args);
    const auto r = test::RunEva(dir_, c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    for (const char* out : {"/x", "/x.pcd", "/x.yaml", "/x.png"}) {
      EXPECT_FALSE(fs::exists(dir_ + out)) << "partial output left: " << out;
    }
  }
  EXPECT_EQ(test::Slurp(dir_ + "/done/summary.json"), "precious");
  EXPECT_EQ(test::Slurp(dir_ + "/done/compare.json"), "precious");
  EXPECT_EQ(test::Slurp(dir_ + "/existing.pcd"), "precious");
}

}  // namespace
}  // namespace eva
