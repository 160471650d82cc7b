#include "eva/eval/trajectory_comparison.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eva/common/error.h"
#include "eva/log/trajectory_io.h"
#include "test_util.h"

namespace eva {
namespace {

Trajectory Moved(const Trajectory& t, const Eigen::Matrix3d& r, const Eigen::Vector3d& d,
                 double time_shift = 0.0) {
  Trajectory m = t;
  const Eigen::Quaterniond q(r);
  for (auto& s : m.samples) {
    s.t_s += time_shift;
    s.position_m = r * s.position_m + d;
    s.velocity_mps = r * s.velocity_mps;
    s.orientation = q * s.orientation;
  }
  return m;
}

const Trajectory& Euroc() {
  static const Trajectory t =
      ReadTrajectory(test::SourcePath("datasets/logs/euroc_V102_groundtruth.csv"));
  return t;
}

// A known rigid motion of the EuRoC ground truth is recovered exactly by se3,
// and by posyaw when it is a yaw; origin recovers it from the first poses.
TEST(TrajectoryComparison, AlignmentRecoversAKnownTransform) {
  const Trajectory& ref = Euroc();
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0.5).normalized()) *
                                Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  const Eigen::Vector3d shift(3.0, -1.0, 0.5);
  CompareOptions o;
  for (const auto& [mode, rotation] :
       std::vector<std::pair<AlignmentMode, Eigen::Matrix3d>>{{AlignmentMode::kSe3, tilt},
                                                              {AlignmentMode::kPosYaw, yaw},
                                                              {AlignmentMode::kOrigin, tilt}}) {
    SCOPED_TRACE(AlignmentModeName(mode));
    o.alignment = mode;
    const TrajectoryComparison c = CompareTrajectories(ref, Moved(ref, rotation, shift), o);
    EXPECT_EQ(c.association.matched(), 16702);
    EXPECT_LT(c.position.max, 1e-6);
    EXPECT_LT((c.alignment.rotation - rotation.transpose()).norm(), 1e-6);
    EXPECT_LT(std::abs(c.speed.max), 1e-9);
  }
  o.alignment = AlignmentMode::kNone;
  const TrajectoryComparison none = CompareTrajectories(ref, Moved(ref, yaw, shift), o);
  EXPECT_GT(none.position.min, 0.5);
  // posyaw cannot undo a tilt: a residual error remains.
  o.alignment = AlignmentMode::kPosYaw;
  EXPECT_GT(CompareTrajectories(ref, Moved(ref, tilt, shift), o).position.rmse, 0.05);
}

// APE statistics equal the closed form for a constant offset plus noise of
// known values.
TEST(TrajectoryComparison, StatisticsOfAKnownError) {
  Trajectory ref;
  ref.has_velocity = true;
  for (int i = 0; i < 100; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    s.position_m = {std::cos(0.1 * i), std::sin(0.1 * i), 0.01 * i};
    ref.samples.push_back(s);
  }
  Trajectory est = ref;
  for (int i = 0; i < 100; ++i) est.samples[i].position_m.x() += (i % 2 == 0 ? 0.1 : 0.3);
  const TrajectoryComparison c = CompareTrajectories(ref, est, {});
  EXPECT_NEAR(c.position.mean, 0.2, 1e-12);
  EXPECT_NEAR(c.position.rmse, std::sqrt((0.01 + 0.09) / 2), 1e-12);
  EXPECT_NEAR(c.position.std_dev, 0.1, 1e-12);
  EXPECT_NEAR(c.position.median, 0.2, 1e-12);
  EXPECT_NEAR(c.axis_rmse_m.x(), c.position.rmse, 1e-12);
  EXPECT_NEAR(c.axis_rmse_m.y(), 0.0, 1e-12);
}

// Association against brute force: nearest within max_dt, and linear
// interpolation at the estimate's stamps.
TEST(TrajectoryComparison, AssociationMatchesBruteForce) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> gap(0.002, 0.03);
  Trajectory ref, est;
  double t = 0.0;
  for (int i = 0; i < 400; ++i) {
    t += gap(rng);
    TrajectorySample s;
    s.t_s = t;
    s.position_m = {t, 2 * t, -t};
    ref.samples.push_back(s);
  }
  t = -0.05;
  for (int i = 0; i < 300; ++i) {
    t += gap(rng) * 1.3;
    TrajectorySample s;
    s.t_s = t;
    est.samples.push_back(s);
  }
  AssociationOptions o;
  o.max_dt_s = 0.004;
  const Association a = AssociateTrajectories(ref, est, o);
  int expected = 0;
  for (const auto& e : est.samples) {
    double best = 1e9;
    for (const auto& r : ref.samples) best = std::min(best, std::abs(r.t_s - e.t_s));
    expected += best <= o.max_dt_s;
  }
  EXPECT_EQ(a.matched(), expected);
  EXPECT_GT(expected, 20);
  EXPECT_LT(expected, 300);
  EXPECT_LE(a.max_abs_dt_s, o.max_dt_s);
  o.interpolate = true;
  const Association b = AssociateTrajectories(ref, est, o);
  for (int k = 0; k < b.matched(); ++k) {  // Linear motion: interpolation is exact.
    EXPECT_LT((b.ref_position_m[k] - Eigen::Vector3d(b.t_s[k], 2 * b.t_s[k], -b.t_s[k])).norm(),
              1e-12);
    EXPECT_GE(b.t_s[k], ref.samples.front().t_s);
    EXPECT_LE(b.t_s[k], ref.samples.back().t_s);
  }
  EXPECT_GT(b.matched(), a.matched());
}

TEST(TrajectoryComparison, DegenerateCasesAreErrors) {
  Trajectory line;
  for (int i = 0; i < 50; ++i) {
    TrajectorySample s;
    s.t_s = i;
    s.position_m = {0.1 * i, 0.0, 1.0};
    line.samples.push_back(s);
  }
  CompareOptions o;
  o.alignment = AlignmentMode::kSe3;
  try {
    CompareTrajectories(line, line, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("straight line"), std::string::npos);
  }
  Trajectory hover = line;
  for (auto& s : hover.samples) s.position_m = {1, 2, 3};
  o.alignment = AlignmentMode::kPosYaw;
  EXPECT_THROW(CompareTrajectories(hover, hover, o), Error);
  o.alignment = AlignmentMode::kOrigin;  // Always defined.
  EXPECT_LT(CompareTrajectories(hover, hover, o).position.max, 1e-12);
  Trajectory later = line;
  for (auto& s : later.samples) s.t_s += 1000;
  try {
    CompareTrajectories(line, later, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no matched time stamps"), std::string::npos);
  }
  EXPECT_THROW(ParseAlignmentMode("sim3"), Error);
}

}  // namespace
}  // namespace eva
