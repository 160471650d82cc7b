// End-to-end tests of `eva fly` through the real binary.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eva/log/log_info.h"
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
  const auto r = test::RunEva(
      dir, "fly f.yaml --vehicle quadrotor --sensing range --seed 3 --bag --mcap --out run");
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
  // flight.mcap: the flight on /eva/odometry, read back as flight.csv to
  // float precision, and one nav_msgs/Path per solve on /eva/plan.
  const Trajectory mcap = ReadTrajectory(dir + "/run/flight.mcap");
  ASSERT_EQ(mcap.size(), csv.size());
  EXPECT_EQ(mcap.velocity_source, "logged");
  for (size_t i = 0; i < csv.size(); ++i) {
    EXPECT_NEAR(mcap.samples[i].t_s, csv.samples[i].t_s, 1e-9);
    EXPECT_LT((csv.samples[i].position_m - mcap.samples[i].position_m).norm(), 1e-6);
    EXPECT_LT((csv.samples[i].velocity_mps - mcap.samples[i].velocity_mps).norm(), 1e-6);
    EXPECT_LT(csv.samples[i].orientation.angularDistance(mcap.samples[i].orientation), 1e-6);
  }
  const LogInfo mcap_info = ReadLogInfo(dir + "/run/flight.mcap");
  ASSERT_EQ(mcap_info.topics.size(), 2u);
  EXPECT_EQ(mcap_info.topics[0].name, "/eva/odometry");
  EXPECT_EQ(mcap_info.topics[0].count, static_cast<int64_t>(csv.size()));
  EXPECT_EQ(mcap_info.topics[1].name, "/eva/plan");
  EXPECT_EQ(mcap_info.topics[1].type, "nav_msgs/Path");

  // One row per knot of every plan.
  const int solves = j["mpcc_solves"].get<int>();
  EXPECT_EQ(mcap_info.topics[1].count, solves);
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
           // Outside explicit bounds (without them the grid would hold the start).
           {"fly --map f.pcd --bounds -20 -2.5 0 20 2.5 3 --start -50 0 1 --goal 19 0 1 --out x",
            "--start lies outside"},
           {"fly f.yaml --config bad.yaml --out x", "bad.yaml: field 'mpcc.max_sped' (line 3)"},
           {"fly f.yaml --config missing.yaml --out x", "missing.yaml: no such file"},
           {"fly f.yaml --vehicle car --out x", "unknown vehicle 'car'"},
           {"fly f.yaml --sensing lidar --out x", "unknown sensing mode"},
           {"fly f.yaml --unknown maybe --out x",
            "--unknown: 'maybe' is neither free nor occupied"},
           {"fly f.yaml --unknown occupied --planner sddm --out x",
            "unknown_is_occupied is for the MPCC planner"},
           {"fly nothere.yaml --out x", "nothere.yaml"},
           {"fly f.yaml --profile fast --out x", "unknown profile 'fast' (default, original)"},
           {"fly f.yaml --planner rrt --out x", "unknown planner 'rrt' (mpcc, sddm)"},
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

// A start, a goal or a route outside the map's data: the grid holds them
// with the margin, for every kind of map (point cloud, mesh, OctoMap).
TEST(CliFlyTest, FliesFromAndToOutsideTheMapsData) {
  const std::string dir = test::ScratchDir("cli_fly_outside");
  // A pillar 1 m wide and 3 m high at the origin, three ways.
  std::vector<Eigen::Vector3d> cells;
  for (double x = -0.45; x < 0.5; x += 0.1)
    for (double y = -0.45; y < 0.5; y += 0.1)
      for (double z = 0.05; z < 3.0; z += 0.1) cells.emplace_back(x, y, z);
  std::ofstream pcd(dir + "/p.pcd");
  pcd << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << cells.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cells.size() << "\nDATA ascii\n";
  for (const auto& c : cells) pcd << c.x() << " " << c.y() << " " << c.z() << "\n";
  pcd.close();
  std::ofstream obj(dir + "/p.obj");
  obj << "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\n"
         "v -0.5 -0.5 3\nv 0.5 -0.5 3\nv 0.5 0.5 3\nv -0.5 0.5 3\n"
         "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n"
         "f 5 6 7\nf 5 7 8\nf 1 3 2\nf 1 4 3\n";
  obj.close();
  octomap::OcTree tree(0.1);
  for (const auto& c : cells) tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), true);
  ASSERT_TRUE(tree.writeBinary(dir + "/p.bt"));
  for (const char* map : {"p.pcd", "p.obj", "p.bt"}) {
    SCOPED_TRACE(map);
    const std::string out = std::string("run_") + map;
    const auto r = test::RunEva(dir, std::string("fly --map ") + map +
                                         " --start -4 0.3 1 --goal 4 -0.3 1 --quiet --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::Slurp(dir + "/" + out + "/summary.json"));
    EXPECT_EQ(j["outcome"], "goal");
    EXPECT_EQ(j["map_bounds"]["source"], "data+points");
    // The start and goal with the 1 m margin around them.
    EXPECT_LE(j["map_bounds"]["min"][0].get<double>(), -5.0);
    EXPECT_GE(j["map_bounds"]["max"][0].get<double>(), 5.0);
    EXPECT_GT(j["min_clearance_m"].get<double>(), 0.1);
  }
}

// A mission through waypoints: the route file is a CSV of x, y, z.
TEST(CliFlyTest, FliesARouteOfWaypoints) {
  const std::string dir = test::ScratchDir("cli_fly_route");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.04 --seed 1 --out f.pcd").exit_code, 0);
  std::ofstream(dir + "/route.csv") << "x,y,z\n-18,0,1\n-10,1.5,1\n0,-1.5,1.5\n10,1.5,1\n-5,0,1\n";
  const auto r = test::RunEva(dir, "fly --map f.yaml --route route.csv --quiet --out run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/run/summary.json"));
  EXPECT_EQ(j["outcome"], "goal");
  EXPECT_EQ(j["route_kind"], "waypoints");
  // Out to x = 10 and back to x = -5: far more than the 13 m start to goal.
  const double length = j["route_length_m"].get<double>();
  EXPECT_GT(length, 40.0);
  EXPECT_NEAR(j["path_length_m"].get<double>(), length, 0.15 * length);
  EXPECT_LT(j["route_coverage_m"].get<double>(), 1.0);
  const auto start = j["start"], goal = j["goal"];
  EXPECT_DOUBLE_EQ(start[0].get<double>(), -18.0);
  EXPECT_DOUBLE_EQ(goal[0].get<double>(), -5.0);
}

TEST(CliFlyTest, BadRoutesExitTwo) {
  const std::string dir = test::ScratchDir("cli_fly_route_bad");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.04 --seed 1 --out f.pcd").exit_code, 0);
  std::ofstream(dir + "/one.csv") << "x,y,z\n-18,0,1\n";
  std::ofstream(dir + "/same.csv") << "x,y,z\n-18,0,1\n-18,0,1\n";
  std::ofstream(dir + "/away.csv") << "x,y,z\n-18,0,1\n0,30,1\n";
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"--map f.yaml --route one.csv",
            "one.csv: route: fewer than two distinct points (1 given)"},
           {"--map f.yaml --route same.csv", "same.csv: route: fewer than two distinct points"},
           {"--map f.yaml --route away.csv",
            "away.csv: the route leaves the map's bounds: its point (0.00, 30.00, 1.00)"},
           {"--map f.yaml --route nothere.csv", "nothere.csv: no such route file"},
           {"--map f.yaml --route away.csv --start 0 0 1", "--route sets the start and the goal"},
           {"--map f.pcd --start -18 0 1 --goal 18 0 1 --margin -2",
            "f.pcd: margin must be zero or a positive number of metres, got -2"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::RunEva(dir, "fly " + c.args + " --out x");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x/summary.json"));
  }
}

// --profile original: the released code's rules; an option given with it
// overrides the profile's value and the summary lists it.
TEST(CliFlyTest, AProfileAndTheOptionsThatOverrideIt) {
  const std::string dir = test::ScratchDir("cli_fly_profile");
  const std::string scene = test::SourcePath("datasets/fidelity/pillar.yaml");
  std::ofstream(dir + "/slow.yaml") << "mpcc: {max_speed_mps: 2.5}\n";
  auto r = test::RunEva(dir, "fly '" + scene +
                                 "' --profile original --no-easa --config slow.yaml "
                                 "--quiet --out run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(test::Slurp(dir + "/run/summary.json"));
  EXPECT_EQ(j["planner"], "mpcc");
  EXPECT_EQ(j["profile"], "original");
  EXPECT_EQ(j["overridden"], nlohmann::json({"mpcc.max_speed_mps", "mpcc.use_easa"}));
  EXPECT_LT(j["max_speed_mps"].get<double>(), 2.5 * 1.1);
  // The profile from the configuration file alone.
  std::ofstream(dir + "/original.yaml") << "planner: {profile: original}\n";
  r = test::RunEva(dir, "fly '" + scene + "' --config original.yaml --quiet --out run2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(test::Slurp(dir + "/run2/summary.json"));
  EXPECT_EQ(j["profile"], "original");
  EXPECT_TRUE(j["overridden"].empty());
}

}  // namespace
}  // namespace eva
