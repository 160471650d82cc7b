// Jacobians of the High-level MPCC's residual blocks against numeric
// differentiation (ceres::GradientChecker), at generic points and at the
// singular ones (hover, zero ESDF gradient, inside an obstacle, far away).
#include "mpcc_residuals.h"

#include <gtest/gtest.h>

#include <random>

#include "gradient_check.h"
#include "random_grid.h"
#include "test_util.h"

namespace eva::internal {
namespace {

// Control points whose knot has the given position, velocity and acceleration
// (per channel x, y, z, theta).
std::vector<std::vector<double>> ControlPointsFor(const Eigen::Vector4d& p,
                                                  const Eigen::Vector4d& v,
                                                  const Eigen::Vector4d& a, double dt) {
  std::vector<std::vector<double>> c(3, std::vector<double>(4));
  for (int k = 0; k < 4; ++k) {
    const auto cp = InitialControlPoints({p[k], v[k], a[k]}, dt);
    for (int b = 0; b < 3; ++b) c[b][k] = cp[b];
  }
  return c;
}

class MpccResidualsTest : public ::testing::Test {
 protected:
  MpccResidualsTest()
      : grid_(test::RandomGrid({30, 30, 14}, 0.1, 0.003, 21)),
        esdf_(Esdf::Compute(grid_)),
        field_(esdf_),
        reference_(MakeReference()) {}

  static ReferenceTrajectory MakeReference() {
    std::vector<Eigen::Vector3d> knots;
    for (int i = 0; i < 60; ++i) knots.emplace_back(-0.8 + 0.04 * i, 2.5 + 0.02 * i * (i % 3), 1.2);
    return ReferenceTrajectory(knots, 0.05);
  }

  OccupancyGrid grid_;
  Esdf esdf_;
  EsdfInterpolator field_;
  // Derivatives below 2 m, the farthest threshold of the terms below (the
  // default EASA distance), beyond which they vanish.
  MemoizedField memo_{&field_, 2.0};
  ReferenceTrajectory reference_;
  const double dt_ = 0.05;
};

TEST_F(MpccResidualsTest, EveryTermMatchesNumericDerivativesAtGenericPoints) {
  MpccLimits limits;
  limits.max_speed_mps = 1.0;  // Low limits so that the penalties are active.
  limits.max_acceleration_mps2 = 2.0;
  limits.max_jerk_mps3 = 3.0;
  EasaParameters easa;
  easa.distance_threshold_m = 0.8;
  const MpccTrackingResidual tracking(&reference_, 5.0, dt_);
  const MpccProgressResidual progress(2.0, 1.0, dt_);
  const MpccCollisionResidual collision(&memo_, 0.5, 10.0, dt_);
  const MpccEasaResidual easa_term(&memo_, easa, 0.1, dt_);
  const MpccKnotLimitResidual knot_limits(limits, 100.0, dt_);
  MpccLimits per_axis = limits;
  per_axis.per_axis = true;
  const MpccKnotLimitResidual axis_limits(per_axis, 100.0, dt_);
  const MpccJerkLimitResidual jerk(limits, 100.0, dt_);
  const MpccJerkLimitResidual axis_jerk(per_axis, 100.0, dt_);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-0.6, 1.6), uy(2.4, 4.6), uz(0.8, 1.6), uv(-2, 2),
      ut(0.1, 2.8);
  std::string log;
  for (int t = 0; t < 60; ++t) {
    const Eigen::Vector4d p(ux(rng), uy(rng), uz(rng), ut(rng)),
        v(uv(rng), uv(rng), uv(rng), uv(rng)), a(uv(rng), uv(rng), uv(rng), uv(rng));
    // Away from the kinks of the hinges and of the piecewise-linear reference.
    const double c = field_.Distance(p.head<3>());
    if (std::abs(c - 0.5) < 1e-3 || std::abs(c - 0.8) < 1e-3) continue;
    if (std::abs(p[3] / 0.05 - std::round(p[3] / 0.05)) < 1e-3) continue;
    // And away from the limits' bounds (within finite-difference reach).
    bool near_bound = std::abs(v.head<3>().norm() - limits.max_speed_mps) < 1e-2 ||
                      std::abs(a.head<3>().norm() - limits.max_acceleration_mps2) < 1e-2 ||
                      std::abs(v[3] - limits.max_progress_rate) < 1e-2 || std::abs(v[3]) < 1e-2;
    for (int k = 0; k < 3; ++k) {
      near_bound = near_bound || std::abs(std::abs(v[k]) - limits.max_speed_mps) < 1e-2 ||
                   std::abs(std::abs(a[k]) - limits.max_acceleration_mps2) < 1e-2;
    }
    if (near_bound) continue;
    const auto blocks = ControlPointsFor(p, v, a, dt_);
    EXPECT_TRUE(test::JacobiansMatch(tracking, blocks, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(progress, blocks, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(collision, blocks, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(easa_term, blocks, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(knot_limits, blocks, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(axis_limits, blocks, &log)) << log;
    auto four = blocks;
    four.push_back(
        {blocks[2][0] + uv(rng) * 0.01, blocks[2][1] - uv(rng) * 0.01, blocks[2][2], blocks[2][3]});
    EXPECT_TRUE(test::JacobiansMatch(jerk, four, &log)) << log;
    EXPECT_TRUE(test::JacobiansMatch(axis_jerk, four, &log)) << log;
  }
}

// The objective reads a term's derivatives in its columns only (kFirstStateColumn, kStateColumns),
// and EvaluateAtKnot zeroes and writes only those: every term's full Jacobian (EvaluateAt,
// zero-initialized) is zero outside them, and EvaluateAtKnot writes the same values inside and
// leaves the rest of the buffer alone.
template <typename Term>
void ExpectOnlyStateColumns(const Term& term, const MpccKnot& knot, bool* any_derivative) {
  constexpr int kResiduals = Term::StateJacobian::RowsAtCompileTime;
  typename Term::StateJacobian full;
  double r_full[kResiduals], r[kResiduals];
  ASSERT_TRUE(term.EvaluateAt(knot, r_full, &full));
  std::vector<double> buffer(kResiduals * 12, std::nan(""));
  ASSERT_TRUE(term.EvaluateAtKnot(knot, r, buffer.data()));
  constexpr int kFirst = Term::kFirstStateColumn, kEnd = kFirst + Term::kStateColumns;
  for (int k = 0; k < kResiduals; ++k) {
    EXPECT_EQ(r[k], r_full[k]);
    for (int c = 0; c < 12; ++c) {
      const double written = buffer[static_cast<size_t>(12 * k + c)];
      if (c >= kFirst && c < kEnd) {
        EXPECT_EQ(written, full(k, c)) << "row " << k << " column " << c;
        *any_derivative = *any_derivative || full(k, c) != 0.0;
      } else {
        EXPECT_EQ(full(k, c), 0.0) << "row " << k << " column " << c << " outside the columns";
        EXPECT_TRUE(std::isnan(written)) << "row " << k << " column " << c << " was written";
      }
    }
  }
  // AddRows from that buffer: the full J^T scales, added to the state.
  double scales[kResiduals], state[12];
  for (int k = 0; k < kResiduals; ++k) scales[k] = k % 3 == 1 ? 0.0 : 0.5 + k;
  for (int c = 0; c < 12; ++c) state[c] = 0.25 * c;
  term.AddRows(scales, buffer.data(), state);
  for (int c = 0; c < 12; ++c) {
    double expected = 0.25 * c;
    for (int k = 0; k < kResiduals; ++k) expected += scales[k] * full(k, c);
    EXPECT_NEAR(state[c], expected, 1e-12 * (1.0 + std::abs(expected))) << "column " << c;
  }
}

TEST_F(MpccResidualsTest, EveryTermWritesItsStateColumnsOnly) {
  MpccLimits limits;
  limits.max_speed_mps = 1.0;
  limits.max_acceleration_mps2 = 2.0;
  MpccLimits per_axis = limits;
  per_axis.per_axis = true;
  per_axis.quadratic = true;
  EasaParameters easa;
  easa.distance_threshold_m = 0.8;
  ProgressRange range{1.0, 2.0};
  const MpccTrackingResidual tracking(&reference_, 5.0, dt_);
  const MpccProgressResidual progress(2.0, 1.0, dt_), reward(2.0, 1.0, dt_, /*linear=*/true);
  const MpccProgressRangeResidual theta(&range, 100.0, dt_);
  const MpccCollisionResidual collision(&memo_, 0.5, 10.0, dt_);
  const MpccEasaResidual easa_term(&memo_, easa, 0.1, dt_);
  const MpccKnotLimitResidual knot_limits(limits, 100.0, dt_), axis_limits(per_axis, 100.0, dt_);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-0.6, 1.6), uy(2.4, 4.6), uz(0.8, 1.6), uv(-3, 3),
      ut(0.1, 2.8);
  bool seen[8] = {};
  for (int t = 0; t < 200; ++t) {
    MpccKnot knot;
    knot.p = Eigen::Vector4d(ux(rng), uy(rng), uz(rng), ut(rng));
    knot.v = Eigen::Vector4d(uv(rng), uv(rng), uv(rng), uv(rng));
    knot.a = Eigen::Vector4d(uv(rng), uv(rng), uv(rng), uv(rng));
    ExpectOnlyStateColumns(tracking, knot, &seen[0]);
    ExpectOnlyStateColumns(progress, knot, &seen[1]);
    ExpectOnlyStateColumns(reward, knot, &seen[2]);
    ExpectOnlyStateColumns(theta, knot, &seen[3]);
    ExpectOnlyStateColumns(collision, knot, &seen[4]);
    ExpectOnlyStateColumns(easa_term, knot, &seen[5]);
    ExpectOnlyStateColumns(knot_limits, knot, &seen[6]);
    ExpectOnlyStateColumns(axis_limits, knot, &seen[7]);
  }
  // Every term had derivatives somewhere (else the test saw nothing).
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(seen[i]) << "term " << i;
}

TEST_F(MpccResidualsTest, SafeAndDifferentiableAtTheSingularPoints) {
  EasaParameters easa;
  const MpccEasaResidual easa_term(&memo_, easa, 0.1, dt_);
  const MpccCollisionResidual collision(&memo_, 0.5, 10.0, dt_);
  const MpccKnotLimitResidual limits(MpccLimits(), 100.0, dt_);
  // An obstacle voxel away from the grid's border (where the field is
  // projected and its derivative jumps), and a point outside the grid.
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (int64_t i = 0; i < grid_.spec().NumVoxels(); ++i) {
    const Eigen::Vector3i v = grid_.spec().VoxelOfIndex(i);
    const bool interior =
        (v.array() >= 3).all() && (v.array() < grid_.spec().dims.array() - 3).all();
    if (grid_.IsOccupied(i) && interior)
      inside = grid_.spec().Centre(v) + Eigen::Vector3d(0.013, -0.021, 0.017);
  }
  ASSERT_NE(inside, Eigen::Vector3d::Zero());
  struct Case {
    const char* name;
    Eigen::Vector3d p, v;
  };
  const Case cases[] = {
      {"hover", {0.31, 3.07, 1.21}, {0, 0, 0}},
      {"inside an obstacle", inside, {1.5, -0.5, 0.2}},
      {"hover inside an obstacle", inside, {0, 0, 0}},
      {"outside the grid", {5.0, 9.0, 7.0}, {-2.0, 0.3, 0.0}},
  };
  std::string log;
  for (const Case& c : cases) {
    const auto blocks =
        ControlPointsFor({c.p.x(), c.p.y(), c.p.z(), 0.3}, {c.v.x(), c.v.y(), c.v.z(), 1.0},
                         {0.1, -0.2, 0.05, 0.0}, dt_);
    for (const ceres::CostFunction* term :
         std::initializer_list<const ceres::CostFunction*>{&easa_term, &collision, &limits}) {
      std::vector<double> r(7, 0.0);
      std::vector<const double*> params = {blocks[0].data(), blocks[1].data(), blocks[2].data()};
      std::vector<double> j0(7 * 4), j1(7 * 4), j2(7 * 4);
      double* jacobians[] = {j0.data(), j1.data(), j2.data()};
      ASSERT_TRUE(term->Evaluate(params.data(), r.data(), jacobians)) << c.name;
      for (int k = 0; k < term->num_residuals(); ++k) EXPECT_TRUE(std::isfinite(r[k])) << c.name;
      for (double x : j0) EXPECT_TRUE(std::isfinite(x)) << c.name;
      EXPECT_TRUE(test::JacobiansMatch(*term, blocks, &log)) << c.name << "\n" << log;
    }
  }
}

// The released code's limits: per-axis quadratic hinges, r = sqrt(w)
// (x - max) above the box and sqrt(w) (-max - x) below, each axis on its
// own; v_theta >= 0 only (no upper limit); the theta range and the linear
// progress reward of the original profile.
TEST_F(MpccResidualsTest, TheReleasedCodesHingesAndProgressTerms) {
  MpccLimits limits;
  limits.per_axis = true;
  limits.quadratic = true;
  limits.min_progress_rate = 0.0;
  limits.max_progress_rate = HUGE_VAL;
  const MpccKnotLimitResidual block(limits, 100.0, dt_);
  MpccKnot knot;
  knot.p = Eigen::Vector4d(0, 0, 1, 2);
  knot.v = Eigen::Vector4d(3.5, -2.0, -3.25, -0.5);  // x and z beyond +-3, v_theta < 0.
  knot.a = Eigen::Vector4d(-7.0, 6.0, 0.0, 0.0);
  double r[7];
  ASSERT_TRUE(block.EvaluateAt(knot, r, nullptr));
  EXPECT_NEAR(r[0], 10.0 * 0.5, 1e-12);
  EXPECT_EQ(r[1], 0.0);
  EXPECT_NEAR(r[2], 10.0 * 0.25, 1e-12);
  EXPECT_NEAR(r[3], 10.0 * 1.0, 1e-12);
  EXPECT_EQ(r[4], 0.0);  // At the bound.
  EXPECT_NEAR(r[6], 10.0 * 0.5, 1e-12);
  knot.v[3] = 1e6;
  ASSERT_TRUE(block.EvaluateAt(knot, r, nullptr));
  EXPECT_EQ(r[6], 0.0);

  ProgressRange range{1.5, 3.0};
  const MpccProgressRangeResidual theta(&range, 100.0, dt_);
  knot.p[3] = 1.2;
  ASSERT_TRUE(theta.EvaluateAt(knot, r, nullptr));
  EXPECT_NEAR(r[0], 10.0 * 0.3, 1e-12);
  knot.p[3] = 2.0;
  ASSERT_TRUE(theta.EvaluateAt(knot, r, nullptr));
  EXPECT_EQ(r[0], 0.0);
  range.hi = 1.9;  // Read at every evaluation.
  ASSERT_TRUE(theta.EvaluateAt(knot, r, nullptr));
  EXPECT_NEAR(r[0], 10.0 * 0.1, 1e-12);

  const MpccProgressResidual reward(2.0, 0.001, dt_, /*linear=*/true);
  EXPECT_TRUE(reward.linear());
  knot.v[3] = 1.5;
  MpccProgressResidual::StateJacobian d;
  ASSERT_TRUE(reward.EvaluateAt(knot, r, &d));
  EXPECT_NEAR(r[0], -0.001 * dt_ * 1.5, 1e-15);  // -w dt v_theta: a reward.
  EXPECT_NEAR(d(0, 7), -0.001 * dt_, 1e-15);
  EXPECT_FALSE(MpccProgressResidual(2.0, 1.0, dt_).linear());
}

}  // namespace
}  // namespace eva::internal
