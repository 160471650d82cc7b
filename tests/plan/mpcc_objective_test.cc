// The High-level MPCC's objective over its control points: its gradient
// against central differences of its value, on a random obstacle field with
// low limits, so that every term is active.
#include "mpcc_objective.h"

#include <gtest/gtest.h>

#include <random>

#include "eva/map/esdf.h"
#include "random_grid.h"
#include "test_util.h"

namespace eva::internal {
namespace {

class MpccObjectiveTest : public ::testing::Test {
 protected:
  MpccObjectiveTest()
      : grid_(test::RandomGrid({30, 30, 14}, 0.1, 0.003, 21)),
        esdf_(Esdf::Compute(grid_)),
        field_(esdf_),
        reference_(MakeReference()) {
    options_.horizon = 12;
    options_.max_speed_mps = 1.0;  // Low limits, so that the penalties are active.
    options_.max_acceleration_mps2 = 2.0;
    options_.max_jerk_mps3 = 3.0;
    options_.easa_distance_m = 0.8;
    // Control points along the reference, perturbed (0.1 mm: enough for some
    // jerks to pass their limit, little enough for central differences).
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 1e-4);
    for (int k = 0; k < options_.horizon + 3; ++k) {
      const double theta = 0.05 * k;
      Eigen::Vector4d c;
      c.head<3>() = reference_.Position(theta);
      c[3] = theta;
      for (int a = 0; a < 4; ++a) c[a] += noise(rng);
      points_.push_back(c);
    }
  }

  static ReferenceTrajectory MakeReference() {
    std::vector<Eigen::Vector3d> knots;
    for (int i = 0; i < 60; ++i)
      knots.emplace_back(-0.8 + 0.06 * i, 3.0 + 0.2 * std::sin(0.05 * i), 1.2);
    return ReferenceTrajectory(knots, 0.05);
  }

  OccupancyGrid grid_;
  Esdf esdf_;
  EsdfInterpolator field_;
  ReferenceTrajectory reference_;
  HighLevelMpccOptions options_;
  std::vector<Eigen::Vector4d> points_;
};

TEST_F(MpccObjectiveTest, GradientMatchesCentralDifferences) {
  const MpccObjective objective(&field_, &reference_, options_);
  std::vector<Eigen::Vector4d> gradient;
  double terms[kNumTerms];
  ASSERT_TRUE(objective.Evaluate(points_, &gradient, terms));
  for (int t = 0; t < kNumTerms; ++t) EXPECT_GT(terms[t], 0.0) << "term " << t;
  const auto value = [&](const std::vector<Eigen::Vector4d>& cp) {
    double f[kNumTerms];
    EXPECT_TRUE(objective.Evaluate(cp, nullptr, f));
    double sum = 0.0;
    for (double x : f) sum += x;
    return sum;
  };
  // The cubic jerk penalty is stiff in control points (a jerk is a third
  // difference over dt^3): its third derivative keeps the step small, and the
  // value's round-off over the step sets the absolute part of the bound.
  const double step = 1e-7;
  const double roundoff = 10.0 * value(points_) * 2.2e-16 / step;
  for (size_t k = 3; k < points_.size(); ++k) {  // The free ones (c_2 on).
    for (int c = 0; c < 4; ++c) {
      auto plus = points_, minus = points_;
      plus[k][c] += step;
      minus[k][c] -= step;
      const double numeric = (value(plus) - value(minus)) / (2.0 * step);
      EXPECT_NEAR(gradient[k][c], numeric, roundoff + 1e-5 * std::abs(numeric))
          << "control point " << k << ", channel " << c;
    }
  }
}

// Sensing updates the map in place between solves; the objective queries
// the field afresh for every knot at every evaluation, so even knots that
// have not moved see the new map.
TEST_F(MpccObjectiveTest, EvaluationSeesAMapUpdatedInPlace) {
  MpccObjective objective(&field_, &reference_, options_);
  double before[kNumTerms], after[kNumTerms], fresh[kNumTerms];
  ASSERT_TRUE(objective.Evaluate(points_, nullptr, before));
  // Obstacles all along the first half of the reference.
  OccupancyGrid grid = grid_;
  for (int64_t i = 0; i < grid.spec().NumVoxels(); ++i) {
    const Eigen::Vector3d c = grid.spec().Centre(grid.spec().VoxelOfIndex(i));
    for (int k = 0; k < 30; ++k)
      if ((c - reference_.knots()[k]).norm() < 0.3) grid.SetOccupied(i);
  }
  esdf_ = Esdf::Compute(grid);  // field_ interpolates the new values.
  ASSERT_TRUE(objective.Evaluate(points_, nullptr, after));
  ASSERT_TRUE(MpccObjective(&field_, &reference_, options_).Evaluate(points_, nullptr, fresh));
  for (int t = 0; t < kNumTerms; ++t) EXPECT_EQ(after[t], fresh[t]) << "term " << t;
  EXPECT_GT(after[kCollision], 2.0 * before[kCollision]);  // 9.9 before, 65.5 after.
}

}  // namespace
}  // namespace eva::internal
