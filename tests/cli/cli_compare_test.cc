// eva compare on real files: the EuRoC ground truth against a copy moved by a
// known transform and written as TUM, a RotorS bag against itself.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

TEST(CliCompareTest, RecoversAMovedEurocTrajectoryAndExportsTum) {
  const std::string dir = test::ScratchDir("cli_compare");
  const std::string gt = test::SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  Trajectory moved = ReadTrajectory(gt);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& s : moved.samples) {
    s.position_m = r * s.position_m + Eigen::Vector3d(1, 2, 3);
    s.t_s += 0.002;  // Within --max-dt.
  }
  WriteTrajectory(dir + "/moved.tum", moved, "tum", false);
  const auto res =
      test::RunEva(dir, "compare '" + gt + "' moved.tum --align posyaw --out c --json");
  ASSERT_EQ(res.exit_code, 0) << res.err;
  EXPECT_NE(res.err.find("matched 16702 of 16702"), std::string::npos) << res.err;
  const auto j = nlohmann::json::parse(res.out);
  EXPECT_LT(j["position_error_m"]["max"].get<double>(), 0.01);  // 2 ms at <= 1.5 m/s.
  EXPECT_EQ(j["association"]["matched"], 16702);
  EXPECT_EQ(j["ref"]["format"], "euroc");
  EXPECT_EQ(j["est"]["format"], "tum");
  // The aligned estimate, as TUM, is the ground truth again.
  const Trajectory aligned = ReadTrajectory(dir + "/c/estimate_aligned.tum");
  const Trajectory truth = ReadTrajectory(gt);
  EXPECT_LT((aligned.samples[5000].position_m - truth.samples[5000].position_m).norm(), 0.01);
  const std::string errors = test::Slurp(dir + "/c/errors.csv");
  EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 16703);
  // Without alignment the shift is the error.
  const auto none = test::RunEva(dir, "compare '" + gt + "' moved.tum --out n --json");
  ASSERT_EQ(none.exit_code, 0);
  EXPECT_GT(nlohmann::json::parse(none.out)["position_error_m"]["min"].get<double>(), 1.0);
}

// A TUM file as the TUM RGB-D benchmark's ground truth comes: a repeated
// stamp. It loads, with a warning and the count in compare.json.
TEST(CliCompareTest, ReadsALogWithRepeatedStamps) {
  const std::string dir = test::ScratchDir("cli_compare_duplicates");
  const std::string gt = test::SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  Trajectory log = ReadTrajectory(gt);
  log.samples.resize(2000);
  WriteTrajectory(dir + "/clean.tum", log, "tum", false);
  // Samples 100 and 1000 repeated, the copies 1 m off: had a copy been read
  // instead of dropped, the comparison would show a 1 m error.
  std::ofstream out(dir + "/dup.tum");
  out.precision(9);
  for (size_t i = 0; i < log.size(); ++i) {
    const TrajectorySample& p = log.samples[i];
    const auto row = [&](double dx) {
      out << std::fixed << p.t_s << " " << p.position_m.x() + dx << " " << p.position_m.y() << " "
          << p.position_m.z() << " 0 0 0 1\n";
    };
    row(0.0);
    if (i == 100 || i == 1000) row(1.0);
  }
  out.close();
  const auto r = test::RunEva(dir, "compare clean.tum dup.tum --out c --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("dup.tum: 2 rows repeat the time stamp of the row before"),
            std::string::npos)
      << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["est"]["duplicate_stamps"], 2);
  EXPECT_EQ(j["ref"]["duplicate_stamps"], 0);
  EXPECT_EQ(j["est"]["samples"], 2000);
  EXPECT_LT(j["position_error_m"]["max"].get<double>(), 1e-6);
}

TEST(CliCompareTest, BagAgainstItselfAndTheErrorCases) {
  const std::string dir = test::ScratchDir("cli_compare_bad");
  const std::string bag = test::SourcePath("datasets/logs/rotors_waypoint_example.bag");
  const std::string gt = test::SourcePath("datasets/logs/euroc_V102_groundtruth.csv");
  const auto same = test::RunEva(dir, "compare '" + bag + "' '" + bag + "' --out s");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("position error (APE)"), std::string::npos);
  {  // A straight flight: se3 alignment is not determined.
    std::ofstream line(dir + "/line.tum");
    for (int i = 0; i < 50; ++i) line << 0.1 * i << " " << 0.2 * i << " 0 1 0 0 0 1\n";
  }
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"compare '" + gt + "' '" + bag + "' --out x", "no matched time stamps"},
           {"compare '" + bag + "' '" + bag + "' --est-topic /nope --out x", "no topic '/nope'"},
           {"compare line.tum line.tum --align se3 --out x", "straight line"},
           {"compare '" + gt + "' '" + gt + "' --align sim3 --out x", "unknown alignment"},
           {"compare '" + gt + "' missing.csv --out x", "missing.csv: no such log file"},
           {"compare '" + gt + "' '" + gt + "' --max-dt -1 --out x", "--max-dt"},
           {"compare '" + gt + "' '" + gt + "' --format tum --out x", "expected 8 fields"},
       }) {
    SCOPED_TRACE(c.args);
    const auto r = test::RunEva(dir, c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x"));
  }
}

}  // namespace
}  // namespace eva
