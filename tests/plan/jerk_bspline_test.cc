#include "eva/plan/jerk_bspline.h"

#include <gtest/gtest.h>

#include <random>

namespace eva {
namespace {

// The knot states of the B-spline equal the exact zero-order-hold rollout of
// the paper's Table I model, for random initial states and jerks.
TEST(JerkBsplineTest, KnotStatesEqualTheTripleIntegratorRollout) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 2.0);
  const double dt = 0.05;
  for (int trial = 0; trial < 50; ++trial) {
    KnotState s{n(rng), n(rng), n(rng)};
    const std::array<double, 3> init = InitialControlPoints(s, dt);
    std::vector<double> c(init.begin(), init.end());  // c_{-1}, c_0, c_1, ...
    const KnotState k0 = KnotFromControlPoints(c[0], c[1], c[2], dt);
    ASSERT_NEAR(k0.p, s.p, 1e-12);
    ASSERT_NEAR(k0.v, s.v, 1e-12);
    ASSERT_NEAR(k0.a, s.a, 1e-10);
    for (int i = 0; i < 40; ++i) {
      const double j = n(rng) * 5.0;
      // Rollout: s_{i+1} = A_3 s_i + B_3 j.
      s = {s.p + dt * s.v + 0.5 * dt * dt * s.a + dt * dt * dt / 6.0 * j,
           s.v + dt * s.a + 0.5 * dt * dt * j, s.a + dt * j};
      c.push_back(NextControlPoint(c[i], c[i + 1], c[i + 2], j, dt));
      EXPECT_NEAR(JerkFromControlPoints(c[i], c[i + 1], c[i + 2], c[i + 3], dt), j, 1e-6);
      const KnotState k = KnotFromControlPoints(c[i + 1], c[i + 2], c[i + 3], dt);
      ASSERT_NEAR(k.p, s.p, 1e-9) << "trial " << trial << " knot " << i + 1;
      ASSERT_NEAR(k.v, s.v, 1e-8);
      ASSERT_NEAR(k.a, s.a, 1e-6);
    }
  }
}

TEST(JerkBsplineTest, WeightsAreTheDerivativesOfTheKnotState) {
  const double dt = 0.05;
  const KnotWeights w(dt);
  const double c[3] = {0.3, -0.2, 0.7};
  const KnotState base = KnotFromControlPoints(c[0], c[1], c[2], dt);
  for (int k = 0; k < 3; ++k) {
    double d[3] = {c[0], c[1], c[2]};
    d[k] += 1.0;  // The map is linear: a unit step gives the derivative.
    const KnotState s = KnotFromControlPoints(d[0], d[1], d[2], dt);
    EXPECT_NEAR(s.p - base.p, w.p[k], 1e-12);
    EXPECT_NEAR(s.v - base.v, w.v[k], 1e-9);
    EXPECT_NEAR(s.a - base.a, w.a[k], 1e-7);
  }
  const std::array<double, 4> jw = JerkWeights(dt);
  const double e[4] = {0.3, -0.2, 0.7, 0.1};
  const double jerk = JerkFromControlPoints(e[0], e[1], e[2], e[3], dt);
  for (int k = 0; k < 4; ++k) {
    double f[4] = {e[0], e[1], e[2], e[3]};
    f[k] += 1.0;
    EXPECT_NEAR(JerkFromControlPoints(f[0], f[1], f[2], f[3], dt) - jerk, jw[k], 1e-6);
  }
}

}  // namespace
}  // namespace eva
