// End-to-end tests of `eva plan reference` through the real binary.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_loader.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(CliPlanTest, ReferenceOnAGeneratedForestWritesGuideReferenceAndSummary) {
  const std::string dir = test::ScratchDir("cli_plan");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 4 --out f.pcd").exit_code, 0);
  const auto r = test::RunEva(dir, "plan reference --scenario f.yaml --out ref");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/ref/summary.json"));
  EXPECT_EQ(j["astar"]["status"], "success");
  const int points = j["guide"]["points"].get<int>();
  EXPECT_EQ(CountLines(test::Slurp(dir + "/ref/guide.csv")), points + 1);
  EXPECT_EQ(CountLines(test::Slurp(dir + "/ref/reference.csv")), points + 1);
  EXPECT_EQ(j["reference"]["horizon"].get<int>(), points - 1);
  EXPECT_GE(j["guide"]["length_m"].get<double>(), 38.0);  // Start to goal is 38 m.
  EXPECT_LT(j["guide"]["length_m"].get<double>(), 42.0);
  EXPECT_GE(j["reference"]["min_clearance_m"].get<double>(), 0.2);
  EXPECT_TRUE(j["low_level_mpc"]["converged"].get<bool>());
  for (const char* key : {"time_ms", "iterations"}) EXPECT_TRUE(j["low_level_mpc"].contains(key));
  EXPECT_TRUE(j["astar"].contains("time_ms"));

  // The reference's distance column is the map's ESDF at its knots.
  const LoadedMap m = LoadMap(dir + "/f.yaml");
  const Esdf esdf = Esdf::Compute(m.grid);
  const EsdfInterpolator interp(esdf);
  std::istringstream rows(test::Slurp(dir + "/ref/reference.csv"));
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line, "theta,x,y,z,dx,dy,dz,distance");
  std::getline(rows, line);
  std::getline(rows, line);
  double v[8];
  char comma;
  std::istringstream fields(line);
  for (int k = 0; k < 8; ++k) fields >> v[k] >> comma;
  EXPECT_DOUBLE_EQ(v[0], 0.05);
  EXPECT_NEAR(v[7], interp.Distance({v[1], v[2], v[3]}), 1e-6);
}

TEST(CliPlanTest, BadStartGoalNoPathAndExistingResults) {
  const std::string dir = test::ScratchDir("cli_plan_bad");
  ASSERT_EQ(test::RunEva(dir, "map gen gate --gate-width 0.3 --out gate.pcd").exit_code, 0);
  // The 0.3 m gate is narrower than the clearance allows: the run completes, no path.
  auto r = test::RunEva(dir, "plan reference --scenario gate.yaml --out none");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no path"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/none/summary.json"));
  EXPECT_EQ(j["astar"]["status"], "no_path");
  EXPECT_FALSE(fs::exists(dir + "/none/reference.csv"));

  r = test::RunEva(dir, "plan reference --map gate.yaml --start 0 0 1 --goal 19 0 1 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("start (0, 0, 1) is blocked"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  r = test::RunEva(dir, "plan reference --map gate.yaml --start -19 0 1 --goal 50 0 1 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("goal (50, 0, 1) lies outside the map"), std::string::npos) << r.err;
  r = test::RunEva(dir, "plan reference --map gate.yaml --start -19 0 1 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
  r = test::RunEva(dir, "plan reference --scenario gate.yaml --dt 0 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dt"), std::string::npos) << r.err;

  ASSERT_EQ(test::RunEva(dir, "map gen gate --out wide.pcd").exit_code, 0);
  ASSERT_EQ(test::RunEva(dir, "plan reference --scenario wide.yaml --out ok").exit_code, 0);
  const std::string before = test::Slurp(dir + "/ok/reference.csv");
  r = test::RunEva(dir, "plan reference --scenario wide.yaml --c-thr 0.9 --out ok");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  EXPECT_EQ(test::Slurp(dir + "/ok/reference.csv"), before);
  ASSERT_EQ(test::RunEva(dir, "plan reference --scenario wide.yaml --c-thr 0.9 --out ok --force")
                .exit_code,
            0);
  EXPECT_NE(test::Slurp(dir + "/ok/reference.csv"), before);
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

TEST(CliPlanLocalTest, OneSolveWritesTheHorizonAndItsSummary) {
  const std::string dir = test::ScratchDir("cli_plan_local");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 2 --out f.pcd").exit_code, 0);
  ASSERT_EQ(test::RunEva(dir, "plan reference --scenario f.yaml --out ref").exit_code, 0);
  auto r = test::RunEva(dir,
                        "plan local --map f.yaml --reference ref/reference.csv "
                        "--state \"-19 0 1 0 0 0 0 0 0\" --out local");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = test::Slurp(dir + "/local/horizon.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,theta,theta_rate,eta,distance");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 42);  // Header and knots 0..40.
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/local/summary.json"));
  EXPECT_TRUE(j["easa"].get<bool>());
  EXPECT_LT(j["final_cost"].get<double>(), j["initial_cost"].get<double>());
  EXPECT_LT(j["max_speed_mps"].get<double>(), 3.0 * 1.05);
  EXPECT_GT(j["max_speed_mps"].get<double>(), 1.0);  // It accelerates from rest.
  r = test::RunEva(dir,
                   "plan local --map f.yaml --reference ref/reference.csv "
                   "--state -19 0 1 0 0 0 0 0 0 --no-easa --out plain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(test::Slurp(dir + "/plain/summary.json"))["costs"]["easa"]
                .get<double>(),
            0.0);
  r = test::RunEva(
      dir, "plan local --map f.yaml --reference ref/reference.csv --state \"1 2 3\" --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--state takes 9 numbers"), std::string::npos) << r.err;
  r = test::RunEva(dir,
                   "plan local --map f.yaml --reference ref/guide.csv --state \"-90 0 1 0 0 0 0 0 "
                   "0\" --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside the map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}

// Without --theta, the progress starts at the state's projection on the
// reference: from the middle of it, the plan goes forward along it.
TEST(CliPlanLocalTest, FromTheMiddleOfAReferenceItPlansForward) {
  const std::string dir = test::ScratchDir("cli_plan_local_middle");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --density 0.16 --seed 2 --out f.pcd").exit_code, 0);
  ASSERT_EQ(test::RunEva(dir, "plan reference --scenario f.yaml --out ref").exit_code, 0);
  // Knot 130 of the reference (theta 6.5 s, 13 m along), flying along it at
  // 2.5 m/s.
  std::ifstream in(dir + "/ref/reference.csv");
  std::string line;
  std::getline(in, line);
  for (int i = 0; i <= 130; ++i) std::getline(in, line);
  std::vector<double> f;
  std::stringstream row(line);
  for (std::string v; std::getline(row, v, ',');) f.push_back(std::stod(v));
  const Eigen::Vector3d p(f[1], f[2], f[3]), d(f[4], f[5], f[6]);
  const Eigen::Vector3d v = 2.5 * d.normalized();
  std::ostringstream state;
  state << p.x() << " " << p.y() << " " << p.z() << " " << v.x() << " " << v.y() << " " << v.z()
        << " 0 0 0";
  const auto r =
      test::RunEva(dir, "plan local --map f.yaml --reference ref/reference.csv --state \"" +
                            state.str() + "\" --out local");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::Slurp(dir + "/local/summary.json"));
  EXPECT_EQ(j["theta"]["initial_source"], "projection");
  // (reference.csv holds its knots and derivatives to a few digits.)
  EXPECT_NEAR(j["theta"]["initial"].get<double>(), f[0], 1e-4);
  EXPECT_EQ(j["theta"]["initial_rate_source"], "reference speed");
  EXPECT_NEAR(j["theta"]["initial_rate"].get<double>(), 2.5 / d.norm(), 0.01);
  // 2 s at 2 to 3 m/s: the progress advances by more than a second of
  // reference (2 m/s), and the plan's end lies ahead along the reference.
  EXPECT_GT(j["theta"]["final"].get<double>(), f[0] + 1.5);
  const std::string csv = test::Slurp(dir + "/local/horizon.csv");
  std::stringstream rows(csv);
  std::string last;
  for (std::string l; std::getline(rows, l);) last = l;
  const double x_end = std::stod(last.substr(last.find(',') + 1));
  EXPECT_GT(x_end, p.x() + 3.0);
  EXPECT_TRUE(j["usable"]["usable"].get<bool>());
  EXPECT_FALSE(j["iteration_limit"].get<bool>());

  // A state far beyond the speed limit: the plan starts there, so it is not
  // usable (exit 1), and says so.
  std::ostringstream fast;
  fast << p.x() << " " << p.y() << " " << p.z() << " 9 0 0 0 0 0";
  const auto u =
      test::RunEva(dir, "plan local --map f.yaml --reference ref/reference.csv --state \"" +
                            fast.str() + "\" --out fast");
  EXPECT_EQ(u.exit_code, 1) << u.err;
  EXPECT_NE(u.err.find("the plan is not usable: it exceeds a limit"), std::string::npos) << u.err;
  EXPECT_FALSE(nlohmann::json::parse(test::Slurp(dir + "/fast/summary.json"))["usable"]["usable"]
                   .get<bool>());
}

}  // namespace
}  // namespace eva
