// Jacobians of the Low-level MPC's residual blocks against Ceres' numeric
// differentiation (ceres::GradientChecker), and their values against the
// paper's terms.
#include <gtest/gtest.h>

#include <random>

#include "ceres_cost.h"
#include "collision_residual.h"
#include "gradient_check.h"
#include "random_grid.h"
#include "similarity_residual.h"
#include "smoothness_residual.h"
#include "test_util.h"

namespace eva::internal {
namespace {

template <typename Term>
void ExpectJacobiansMatch(const Term& term, std::vector<std::vector<double>> blocks) {
  std::string log;
  EXPECT_TRUE(test::JacobiansMatch(CeresCost<Term>(term), std::move(blocks), &log, 1e-4, 1e-5))
      << log;
}

TEST(LowLevelResidualsTest, SimilarityIsTheWeightedOffset) {
  const SimilarityResidual r({1.0, -2.0, 0.5}, 4.0);
  std::vector<double> p = {1.5, -1.0, 0.0};
  double residual[3];
  const double* params[] = {p.data()};
  r.Evaluate(params, residual, nullptr);
  EXPECT_DOUBLE_EQ(residual[0], 1.0);  // sqrt(4) * 0.5
  EXPECT_DOUBLE_EQ(residual[1], 2.0);
  EXPECT_DOUBLE_EQ(residual[2], -1.0);
  ExpectJacobiansMatch(r, {p});
}

TEST(LowLevelResidualsTest, SmoothnessIsTheWeightedInputDifference) {
  const double dt = 0.05, weight = 5.0;
  const SmoothnessResidual r(dt, weight);
  std::vector<double> a = {0, 0, 0}, b = {0.1, 0.02, 0}, c = {0.25, 0.0, 0.01};
  double residual[3];
  const double* params[] = {a.data(), b.data(), c.data()};
  r.Evaluate(params, residual, nullptr);
  for (int k = 0; k < 3; ++k) {
    const double u1 = (b[k] - a[k]) / dt, u2 = (c[k] - b[k]) / dt;
    EXPECT_NEAR(residual[k], std::sqrt(weight) * (u2 - u1), 1e-12);
  }
  ExpectJacobiansMatch(r, {a, b, c});
}

TEST(LowLevelResidualsTest, CollisionIsTheHingeOfTheDistanceWithTheEsdfGradient) {
  const OccupancyGrid grid = test::RandomGrid({24, 20, 14}, 0.1, 0.004, 5);
  const Esdf esdf = Esdf::Compute(grid);
  const EsdfInterpolator interp(esdf);
  const double threshold = 0.7, weight = 2.0;
  const CollisionResidual r(&interp, threshold, weight);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ux(-0.7, 1.1), uy(2.2, 3.8), uz(0.7, 1.6);
  int active = 0;
  for (int t = 0; t < 200; ++t) {
    std::vector<double> p = {ux(rng), uy(rng), uz(rng)};
    double residual;
    const double* params[] = {p.data()};
    r.Evaluate(params, &residual, nullptr);
    const double c = interp.Distance({p[0], p[1], p[2]});
    EXPECT_NEAR(residual, c < threshold ? std::sqrt(weight) * (threshold - c) : 0.0, 1e-12);
    // Without a Jacobian the value alone is computed: the same, to the bit.
    double residual_with_jacobian, jacobian[3];
    double* jacobians[] = {jacobian};
    r.Evaluate(params, &residual_with_jacobian, jacobians);
    ASSERT_EQ(residual, residual_with_jacobian) << t;
    if (std::abs(c - threshold) < 1e-3) continue;  // The hinge's kink: no finite difference.
    active += c < threshold;
    ExpectJacobiansMatch(r, {p});
  }
  EXPECT_GT(active, 50);
}

}  // namespace
}  // namespace eva::internal
