// eva replan on a flight eva logged (datasets/flights): the open-loop plans
// follow the logged flight, and the closed-loop re-flight with the same
// planner reproduces it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

TEST(CliReplanTest, ReplansAndReFliesALoggedFlight) {
  const std::string dir = test::ScratchDir("cli_replan");
  const std::string data = test::SourcePath("datasets/flights/forest-0.16-seed1");
  const auto r = test::RunEva(dir, "replan --map '" + data + "/forest.yaml' --log '" + data +
                                       "/flight.bag' --every 100 --vehicle quadrotor --sensing "
                                       "range --seed 1 --out rp");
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
  // and the loop (replanning, range sensing, EASA) amplifies that: the
  // re-flight takes the same side of every pillar but slows for a pillar the
  // logged flight passed faster (measured: 15.79 s against 15.03 s, position
  // RMSE 1.27 m at the same time from the start; 0.87 and 1.47 m with the two
  // previous versions of the solver and of the logged flight).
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

TEST(CliReplanTest, BadInputExitsTwo) {
  const std::string dir = test::ScratchDir("cli_replan_bad");
  const std::string data = test::SourcePath("datasets/flights/forest-0.16-seed1");
  std::ofstream(dir + "/far.tum") << "0 100 0 1 0 0 0 1\n1 101 0 1 0 0 0 1\n2 102 0 1 0 0 0 1\n"
                                     "3 103 0 1 0 0 0 1\n4 104 0 1 0 0 0 1\n";
  struct Case {
    std::string args, expected;
  };
  const std::string map = "--map '" + data + "/forest.yaml' ";
  for (const Case& c : std::vector<Case>{
           {map + "--log far.tum --out x", "the log lies outside the map (5 of 5 samples"},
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
