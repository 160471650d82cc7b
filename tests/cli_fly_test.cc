// End-to-end tests of `eva fly` through the real binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliFlyTest, FliesAGeneratedForestAndWritesTheFlightDirectory) {
  const std::string dir = test::ScratchDir("cli_fly");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 2 --out f.pcd").exit_code, 0);
  const auto r =
      test::RunEva(dir, "fly f.yaml --vehicle quadrotor --sensing range --seed 3 --bag --out run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("eva fly: t "), std::string::npos);  // Progress lines.
  EXPECT_NE(r.err.find("goal: "), std::string::npos);
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/run/summary.json"));
  for (const char* key : {"outcome", "flight_time_s", "path_length_m", "mean_speed_mps",
                          "max_speed_mps", "min_clearance_m", "max_acc_mps2", "jerk_integral",
                          "tracking_rms_m", "mpcc_solve_ms", "replans", "sim_wall_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["outcome"], "goal");
  EXPECT_EQ(j["vehicle"], "quadrotor");
  EXPECT_EQ(j["sensing"], "range");
  for (const char* key : {"median", "p99", "max"}) EXPECT_TRUE(j["mpcc_solve_ms"].contains(key));
  EXPECT_GT(j["tracking_rms_m"].get<double>(), 0.0);

  // flight.csv and flight.bag hold the same flight; eva reads both back.
  const Trajectory csv = ReadTrajectory(dir + "/run/flight.csv");
  const Trajectory bag = ReadTrajectory(dir + "/run/flight.bag");
  ASSERT_EQ(csv.size(), bag.size());
  EXPECT_EQ(csv.velocity_source, "logged");
  EXPECT_NEAR(csv.duration_s(), j["flight_time_s"].get<double>() - 0.01, 1e-6);
  for (size_t i = 0; i < csv.size(); i += 97) {
    EXPECT_LT((csv.samples[i].position_m - bag.samples[i].position_m).norm(), 1e-6);
    EXPECT_LT((csv.samples[i].velocity_mps - bag.samples[i].velocity_mps).norm(), 1e-6);
  }
  // One row per knot of every plan.
  const int solves = j["mpcc_solves"].get<int>();
  EXPECT_EQ(CountLines(test::Slurp(dir + "/run/plans.csv")), 1 + solves * 41);
  EXPECT_GT(CountLines(test::Slurp(dir + "/run/reference.csv")), 1 + 5 * 50);

  // The same command again: refused (exit 2) without --force, the results kept.
  const auto before = fs::last_write_time(dir + "/run/summary.json");
  const auto again = test::RunEva(dir, "fly f.yaml --out run");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(dir + "/run/summary.json"), before);
  EXPECT_EQ(test::RunEva(dir, "fly f.yaml --quiet --out run --force").exit_code, 0);
}

// --unknown occupied: unseen space occupied to the local planner; the
// summary says so and the flight, slower, still reaches the goal.
TEST(CliFlyTest, UnseenSpaceCanBeOccupiedToThePlanner) {
  const std::string dir = test::ScratchDir("cli_fly_unknown");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 1 --out f.pcd").exit_code, 0);
  double flight_time_s[2];
  for (int occupied = 0; occupied < 2; ++occupied) {
    const std::string out = occupied ? "occupied" : "free";
    const auto r =
        test::RunEva(dir, "fly f.yaml --sensing range --unknown " + out + " --quiet --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::Slurp(dir + "/" + out + "/summary.json"));
    EXPECT_EQ(j["unknown_is_occupied"].get<bool>(), occupied == 1);
    EXPECT_EQ(j["outcome"], "goal");
    flight_time_s[occupied] = j["flight_time_s"].get<double>();
  }
  EXPECT_GT(flight_time_s[1], flight_time_s[0]);
}

TEST(CliFlyTest, ANegativeVerdictExitsOneAndStillWritesTheFlight) {
  const std::string dir = test::ScratchDir("cli_fly_timeout");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.04 --seed 1 --out f.pcd").exit_code, 0);
  const auto r = test::RunEva(dir, "fly f.yaml --max-time 2 --quiet --out run");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("timeout"), std::string::npos);
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/run/summary.json"));
  EXPECT_EQ(j["outcome"], "timeout");
}

TEST(CliFlyTest, BadInputExitsTwoAndNamesTheProblem) {
  const std::string dir = test::ScratchDir("cli_fly_bad");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.04 --seed 1 --out f.pcd").exit_code, 0);
  std::ofstream(dir + "/bad.yaml") << "mpcc:\n  use_easa: false\n  max_sped: 2\n";
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"fly --out x", "give a scenario"},
           {"fly --map f.pcd --out x", "--start"},
           {"fly --map f.pcd --start -50 0 1 --goal 19 0 1 --out x", "--start lies outside"},
           {"fly f.yaml --config bad.yaml --out x", "bad.yaml: field 'mpcc.max_sped' (line 3)"},
           {"fly f.yaml --config missing.yaml --out x", "missing.yaml: no such file"},
           {"fly f.yaml --vehicle car --out x", "unknown vehicle 'car'"},
           {"fly f.yaml --sensing lidar --out x", "unknown sensing mode"},
           {"fly f.yaml --unknown maybe --out x",
            "--unknown: 'maybe' is neither free nor occupied"},
           {"fly f.yaml --unknown occupied --planner sddm --out x",
            "unknown_is_occupied is for the MPCC planner"},
           {"fly nothere.yaml --out x", "nothere.yaml"},
           {"fly f.yaml --out /proc/eva_cannot_write_here", "/proc"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::RunEva(dir, c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x"));
  }
}

// --plot runs the matplotlib scripts (Debian's python3-matplotlib) on the
// files just written: PNG files named after what they show.
TEST(CliFlyTest, PlotsAreWrittenAsPngFiles) {
  const std::string dir = test::ScratchDir("cli_fly_plots");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 1 --size 12 5 3 --out f.pcd")
                .exit_code,
            0);
  const auto fly = test::RunEva(dir, "fly f.yaml --quiet --plot --out run");
  ASSERT_EQ(fly.exit_code, 0) << fly.err;
  const auto cmp = test::RunEva(dir, "compare run/flight.csv run/flight.csv --plot --out cmp");
  ASSERT_EQ(cmp.exit_code, 0) << cmp.err;
  for (const char* png :
       {"run/plots/top_view_speed.png", "run/plots/speed_and_obstacle_distance.png",
        "cmp/plots/position_error_over_time.png", "cmp/plots/top_view_ref_and_estimate.png"}) {
    const std::string bytes = test::Slurp(dir + "/" + png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  EXPECT_EQ(fly.err.find("warning: plotting failed"), std::string::npos) << fly.err;
}

}  // namespace
}  // namespace eva
