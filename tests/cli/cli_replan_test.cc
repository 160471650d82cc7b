// eva replan on a flight eva logged (datasets/flights): the open-loop plans
// follow the logged flight, and the closed-loop re-flight with the same
// planner reproduces it; on a real flight (EuRoC V1_02), the re-flight
// follows the route the log took.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

TEST(CliReplanTest, ReplansAndReFliesALoggedFlight) {
  const std::string dir = test::ScratchDir("cli_replan");
  const std::string data = test::SourcePath("datasets/flights/forest-0.16-seed1");
  const auto r = test::RunEva(dir, "replan --map '" + data + "/forest.yaml' --log '" + data +
                                       "/flight.bag' --every 100 --vehicle quadrotor --sensing "
                                       "range --seed 1 --route goal --out rp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The bag holds the flight of flight.csv (eva's CSV log: a header line, then
  // one line per sample, time first). --every 100 plans from samples 0, 100,
  // ... that have at least one planning step (0.05 s) of log after them.
  std::ifstream logged(data + "/flight.csv");
  std::string line;
  std::getline(logged, line);
  std::vector<double> times;
  while (std::getline(logged, line)) times.push_back(std::stod(line));
  const long samples = static_cast<long>(times.size());
  long instants = 0;
  for (long i = 0; i < samples; i += 100) instants += times[i] + 0.05 <= times.back() + 1e-9;
  const std::string planned = std::to_string(instants);
  EXPECT_NE(r.out.find("open loop: " + planned + " of " + planned + " instants planned"),
            std::string::npos)
      << r.out;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/rp/replan.json"));
  EXPECT_EQ(j["log"]["samples"], samples);
  EXPECT_EQ(j["log"]["topic"], "/eva/odometry");
  EXPECT_EQ(j["open_loop"]["planned"], instants);
  // Each 2 s plan from a logged state stays near what was flown from there.
  EXPECT_LT(j["open_loop"]["position_rms_m"]["mean"].get<double>(), 0.5);
  const std::string csv = test::Slurp(dir + "/rp/open_loop.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), instants + 1);
  // The same planner re-flies the same flight. It starts one control step in,
  // and the loop (replanning, range sensing, EASA) can amplify that: the
  // re-flight takes the same side of every pillar (measured: 14.95 s against
  // 14.84 s, position RMSE 0.21 m at the same time from the start; with
  // earlier versions of the solver and of the logged flight up to 1.47 m,
  // where the re-flight slowed for a pillar the log passed faster).
  const auto& c = j["closed_loop"];
  EXPECT_EQ(c["outcome"], "goal");
  EXPECT_NEAR(c["flight_time_s"]["replanned"].get<double>(),
              c["flight_time_s"]["logged"].get<double>(), 1.0);
  EXPECT_NEAR(c["path_length_m"]["replanned"].get<double>(),
              c["path_length_m"]["logged"].get<double>(), 1.0);
  EXPECT_LT(c["ape_m"]["rmse"].get<double>(), 2.0);
  EXPECT_GT(c["ape_m"]["pairs"].get<int>(), 1400);
  EXPECT_TRUE(fs::exists(dir + "/rp/refly/flight.csv"));
  EXPECT_TRUE(fs::exists(dir + "/rp/refly/summary.json"));
}

// EuRoC MAV Vicon Room 1 02: a real 83.5 s flight of 75.9 m with many loops,
// ending 1 cm from where it began, replanned in an empty room that holds it.
TEST(CliReplanTest, ReFliesTheRouteOfARealFlight) {
  const std::string dir = test::ScratchDir("cli_replan_euroc");
  ASSERT_EQ(test::RunEva(dir, "map gen room --size 8 10 3.2 --out room.pcd").exit_code, 0);
  const std::string log = test::SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  const auto r =
      test::RunEva(dir, "replan --map room.yaml --log '" + log + "' --every 200 --plot --out rp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/rp/replan.json"));
  EXPECT_EQ(j["route"], "log");
  const auto& c = j["closed_loop"];
  EXPECT_EQ(c["outcome"], "goal");
  const double logged = c["path_length_m"]["logged"].get<double>();
  EXPECT_NEAR(logged, 75.89, 0.01);
  // The whole route, in order (measured: 69.4 m, 8.6 % shorter: the
  // re-flight at 1.5 m/s rounds the log's tightest turns).
  EXPECT_NEAR(c["path_length_m"]["replanned"].get<double>(), logged, 0.15 * logged);
  // Every logged point near the re-flown path (measured: 0.26 m).
  EXPECT_LT(c["route_coverage_m"].get<double>(), 1.0);
  EXPECT_GT(c["flight_time_s"]["replanned"].get<double>(), logged / 3.0);
  // The open-loop plans, 2 s from every 200th logged state along the route
  // ahead: EVA flies the route faster than the pilot did (1.5 against 0.9
  // m/s on average), so a plan runs ahead of the log in time, by about 0.6
  // m/s x t: an RMS of 0.6 x 2 / sqrt(3) = 0.69 m over the horizon from that
  // alone (measured: 0.63 m). A plan that left the route would be metres off.
  EXPECT_EQ(j["open_loop"]["planned"], j["open_loop"]["instants"]);
  EXPECT_LT(j["open_loop"]["position_rms_m"]["mean"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(dir + "/rp/open_loop_plans.csv"));
  EXPECT_TRUE(fs::exists(dir + "/rp/log.csv"));
  // One top view of the log, the plans and the re-flight; the plans' distance
  // to the log over time; the re-flight's own plots.
  for (const char* png : {"plots/route_top_view.png", "plots/open_loop_error_over_time.png",
                          "refly/plots/top_view_speed.png"}) {
    EXPECT_GT(fs::file_size(dir + "/rp/" + png), 10000u) << png;
  }

  // --route goal: A* to the log's last point, 1 cm from its first; the
  // re-flight ends at once (what eva did before routes).
  const auto g = test::RunEva(
      dir, "replan --map room.yaml --log '" + log + "' --every 200 --route goal --out rg");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto jg = nlohmann::json::parse(test::Slurp(dir + "/rg/replan.json"));
  EXPECT_LT(jg["closed_loop"]["flight_time_s"]["replanned"].get<double>(), 0.1);
  EXPECT_LT(jg["closed_loop"]["path_length_m"]["replanned"].get<double>(), 0.1);
  EXPECT_GT(jg["closed_loop"]["route_coverage_m"].get<double>(), 3.0);
}

// Maps whose data does not hold the take-off: the grid grows to hold the
// log, with the margin around it.
TEST(CliReplanTest, ALogOutsideTheCloudIsReplanned) {
  const std::string dir = test::ScratchDir("cli_replan_outside");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 1 --out f.pcd").exit_code, 0);
  // A log from x = -25 (outside the cloud, which spans x in [-20, 20]) along
  // the forest's side.
  std::ofstream tum(dir + "/outside.tum");
  for (int i = 0; i <= 60; ++i) tum << 0.5 * i << " " << -25.0 + 0.5 * i << " 3.5 1 0 0 0 1\n";
  tum.close();
  const auto r = test::RunEva(dir, "replan --map f.pcd --log outside.tum --every 20 --out rp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/rp/replan.json"));
  EXPECT_EQ(j["map_bounds"]["source"], "data+points");
  EXPECT_LE(j["map_bounds"]["min"][0].get<double>(), -26.0);
  EXPECT_GE(j["map_bounds"]["max"][1].get<double>(), 4.5);
  EXPECT_EQ(j["log"]["samples_outside_map"], 0);
  EXPECT_EQ(j["closed_loop"]["outcome"], "goal");
}

TEST(CliReplanTest, BadInputExitsTwo) {
  const std::string dir = test::ScratchDir("cli_replan_bad");
  const std::string data = test::SourcePath("datasets/flights/forest-0.16-seed1");
  std::ofstream(dir + "/far.tum") << "0 100 0 1 0 0 0 1\n1 101 0 1 0 0 0 1\n2 102 0 1 0 0 0 1\n"
                                     "3 103 0 1 0 0 0 1\n4 104 0 1 0 0 0 1\n";
  // Hovering in one place: no route to follow.
  std::ofstream still(dir + "/still.tum");
  for (int i = 0; i < 10; ++i) still << i << " 0 0 1 0 0 0 1\n";
  still.close();
  std::ofstream(dir + "/one.tum") << "0 0 0 1 0 0 0 1\n";
  struct Case {
    std::string args, expected;
  };
  const std::string map = "--map '" + data + "/forest.yaml' ";
  for (const Case& c : std::vector<Case>{
           {map + "--log far.tum --route goal --out x",
            "the log lies outside the map (5 of 5 samples"},
           {map + "--log far.tum --out x",
            "far.tum: the log leaves the map's bounds: sample 1 at (100.00, 0.00, 1.00)"},
           {map + "--log still.tum --out x", "still.tum: --route log needs a log that moves"},
           {map + "--log one.tum --out x",
            "one.tum: 1 valid samples; a trajectory needs at least two"},
           {map + "--log far.tum --margin -1 --out x", "margin must be zero or a positive number"},
           {map + "--log far.tum --route everywhere --out x", "--route: 'everywhere' is neither"},
           {map + "--log '" + data + "/flight.bag' --topic /odom --out x", "no topic '/odom'"},
           {map + "--log '" + data + "/flight.bag' --every 0 --out x", "--every"},
           {"--log '" + data + "/flight.bag' --out x", "give --map"},
           {map + "--log nothere.csv --out x", "nothere.csv: no such log file"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::RunEva(dir, "replan " + c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x/replan.json"));
  }
}

}  // namespace
}  // namespace eva
