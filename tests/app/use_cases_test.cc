// The use cases' own rules (eva/app/), below the CLI and Python that adapt
// them: which missions a flight takes, what a log's read reports.
#include <gtest/gtest.h>

#include <fstream>

#include "eva/app/fly.h"
#include "eva/app/log_reading.h"
#include "eva/app/replan.h"
#include "eva/common/error.h"
#include "test_util.h"

namespace eva {
namespace {

using test::ScratchDir;
using test::SourcePath;

std::string ErrorOf(const FlightRequest& r) {
  return test::ErrorOf([&] { Fly(r); });
}

TEST(UseCasesTest, AFlightNeedsAMissionAndAMapThatHoldsIt) {
  FlightRequest r;
  r.map.path = SourcePath("datasets/fidelity/corridor.pcd");
  EXPECT_NE(ErrorOf(r).find("give a scenario file, or a map with start and goal, or a route"),
            std::string::npos);
  r.start_m = Eigen::Vector3d(-10, 0, 1);
  r.route = RouteFile{"", Route({{0, 0, 1}, {1, 0, 1}}), "points", 2};
  EXPECT_NE(ErrorOf(r).find("a route sets the start and the goal"), std::string::npos);
  r.route.reset();
  r.goal_m = Eigen::Vector3d(10, 0, 1);
  r.map.options.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -2, 0), Eigen::Vector3d(5, 2, 3));
  EXPECT_EQ(ErrorOf(r),
            "the start lies outside the map: (-10.00, 0.00, 1.00) is not in [-5.00, 5.00] x "
            "[-2.00, 2.00] x [0.00, 3.00]");
}

TEST(UseCasesTest, AScenarioFileGivesTheStartAndGoalNotGiven) {
  FlightRequest r;
  r.map.path = SourcePath("datasets/fidelity/free.yaml");
  r.goal_m = Eigen::Vector3d(0, 0, 1);
  r.options.max_flight_time_s = 30.0;
  const FlightReport report = Fly(r);
  EXPECT_EQ(report.mission.goal_m, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(report.mission.start_m, ReadScenario(r.map.path).start_m);
  EXPECT_TRUE(report.ReachedGoal()) << report.log.summary.message;
  EXPECT_EQ(report.SummaryJson()["goal"], nlohmann::json({0.0, 0.0, 1.0}));
  EXPECT_EQ(report.SummaryJson()["outcome"], "goal");
}

TEST(UseCasesTest, AReadReportsItsWarningsAndTheSameObjectForEveryResultFile) {
  const std::string dir = ScratchDir("use_cases_log");
  const std::string path = dir + "/dup.tum";
  {
    std::ofstream out(path);
    for (int i = 0; i < 8; ++i) out << 0.1 * i << " " << i << " 0 0 0 0 0 1\n";
    out << 0.7 << " 9 0 0 0 0 0 1\n";  // The stamp of the row before.
  }
  const LogRead read = ReadLog(path);
  ASSERT_EQ(read.warnings.size(), 1u);
  EXPECT_EQ(read.warnings[0], path +
                                  ": 1 rows repeat the time stamp of the row before; the "
                                  "first of each is kept");
  const nlohmann::json j = read.Json();
  EXPECT_EQ(j["samples"], 8);
  EXPECT_EQ(j["duplicate_stamps"], 1);
  EXPECT_EQ(j["format"], "tum");
  EXPECT_FALSE(j.contains("rows"));
  const nlohmann::json detail = read.DetailJson();
  EXPECT_EQ(detail["rows"], 8);
  for (const auto& [key, value] : j.items()) EXPECT_EQ(detail[key], value) << key;
}

TEST(UseCasesTest, AReplanOfALogThatDoesNotMoveSaysSo) {
  ReplanRequest r;
  r.map.path = SourcePath("datasets/fidelity/free.yaml");
  LogRead still;
  for (int i = 0; i < 5; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    s.position_m = {0, 0, 1};
    still.trajectory.samples.push_back(s);
  }
  r.log = still;
  r.log_path = "still.tum";
  const std::string error = test::ErrorOf([&] { ReplanLog(r); });
  EXPECT_NE(error.find("still.tum: --route log needs a log that moves"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace eva
