#include "easa.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "random_grid.h"
#include "test_util.h"

namespace eva::internal {
namespace {

// r(p, v) through the real interpolated field, for finite differences.
double Residual(const EsdfInterpolator& f, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                const EasaParameters& q) {
  return EvaluateEasa(f.Evaluate(p), v, q).residual;
}

TEST(EasaTest, RiskWeightIsNearTwoTowardsAndNearZeroAwayFromObstacles) {
  EXPECT_NEAR(EasaRiskWeight(-1.0, 3.0), 2.0 / (1.0 + std::exp(-3.0)), 1e-15);  // 1.905
  EXPECT_GT(EasaRiskWeight(-1.0, 3.0), 1.9);
  EXPECT_LT(EasaRiskWeight(1.0, 3.0), 0.1);
  EXPECT_DOUBLE_EQ(EasaRiskWeight(0.0, 3.0), 1.0);
  EXPECT_TRUE(std::isfinite(EasaRiskWeight(1e6, 3.0)) && std::isfinite(EasaRiskWeight(-1e6, 3.0)));
  // The derivative is negative: the paper's eq. (fe_d) prints it positive.
  for (double beta : {-1.0, -0.3, 0.0, 0.5, 1.0}) {
    const double fd = (EasaRiskWeight(beta + 1e-6, 3.0) - EasaRiskWeight(beta - 1e-6, 3.0)) / 2e-6;
    EXPECT_NEAR(EasaRiskWeightDerivative(beta, 3.0), fd, 1e-8);
    EXPECT_LT(EasaRiskWeightDerivative(beta, 3.0), 0.0);
  }
}

TEST(EasaTest, DerivativesMatchFiniteDifferencesThroughTheTricubicField) {
  const OccupancyGrid grid = test::RandomGrid({30, 30, 14}, 0.1, 0.003, 13);
  const Esdf esdf = Esdf::Compute(grid);
  const EsdfInterpolator field(esdf);
  EasaParameters q;
  q.distance_threshold_m = 0.8;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(-0.6, 1.6), uy(2.4, 4.6), uz(0.8, 1.6), uv(-3, 3);
  int active = 0;
  const double h = 1e-6;
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng)), v(uv(rng), uv(rng), uv(rng));
    const EasaValue e = EvaluateEasa(field.Evaluate(p), v, q);
    ASSERT_TRUE(std::isfinite(e.residual));
    if (e.residual == 0.0) continue;
    // Skip points within a finite-difference step of the hinge's kink.
    if (std::abs(field.Distance(p) - q.distance_threshold_m) < 1e-4) continue;
    ++active;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(a) * h;
      const double fd_p = (Residual(field, p + d, v, q) - Residual(field, p - d, v, q)) / (2 * h);
      const double fd_v = (Residual(field, p, v + d, q) - Residual(field, p, v - d, q)) / (2 * h);
      EXPECT_NEAR(e.d_position[a], fd_p, 1e-4 * (1 + std::abs(fd_p)))
          << p.transpose() << " | " << v.transpose();
      EXPECT_NEAR(e.d_velocity[a], fd_v, 1e-5 * (1 + std::abs(fd_v)));
    }
  }
  EXPECT_GT(active, 100);
}

DistanceSample Sample(double distance, const Eigen::Vector3d& gradient) {
  DistanceSample s;
  s.distance_m = distance;
  s.gradient = gradient;
  s.hessian << 0.3, 0.1, 0.0, 0.1, -0.2, 0.05, 0.0, 0.05, 0.4;
  s.in_bounds = true;
  return s;
}

// r(p, v) with a locally quadratic analytic field, for the singular points.
double QuadraticResidual(const DistanceSample& at0, const Eigen::Vector3d& dp,
                         const Eigen::Vector3d& v, const EasaParameters& q) {
  DistanceSample s = at0;
  s.distance_m = at0.distance_m + at0.gradient.dot(dp) + 0.5 * dp.dot(at0.hessian * dp);
  s.gradient = at0.gradient + at0.hessian * dp;
  return EvaluateEasa(s, v, q).residual;
}

TEST(EasaTest, SafeAndDifferentiableAtTheSingularPoints) {
  const EasaParameters q;
  struct Case {
    const char* name;
    DistanceSample field;
    Eigen::Vector3d v;
  };
  const Case cases[] = {
      {"hover", Sample(0.5, {1, 0, 0}), {0, 0, 0}},
      {"medial axis", Sample(0.5, {0, 0, 0}), {1.5, 0.2, 0}},
      {"hover on the medial axis", Sample(0.5, {0, 0, 0}), {0, 0, 0}},
      {"inside an obstacle", Sample(-0.3, {-0.6, 0.8, 0}), {2, 0, 0}},
      {"far from obstacles", Sample(5.0, {1, 0, 0}), {-3, 0, 0}},
  };
  const double h = 1e-6;
  for (const Case& c : cases) {
    const EasaValue e = EvaluateEasa(c.field, c.v, q);
    EXPECT_TRUE(std::isfinite(e.residual) && e.d_position.allFinite() && e.d_velocity.allFinite())
        << c.name;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(a) * h;
      const double fd_p =
          (QuadraticResidual(c.field, d, c.v, q) - QuadraticResidual(c.field, -d, c.v, q)) /
          (2 * h);
      const double fd_v = (QuadraticResidual(c.field, Eigen::Vector3d::Zero(), c.v + d, q) -
                           QuadraticResidual(c.field, Eigen::Vector3d::Zero(), c.v - d, q)) /
                          (2 * h);
      EXPECT_NEAR(e.d_position[a], fd_p, 1e-5 * (1 + std::abs(fd_p))) << c.name << " axis " << a;
      EXPECT_NEAR(e.d_velocity[a], fd_v, 1e-5 * (1 + std::abs(fd_v))) << c.name << " axis " << a;
    }
  }
  EXPECT_EQ(EvaluateEasa(cases[4].field, cases[4].v, q).residual, 0.0);
  EXPECT_DOUBLE_EQ(EvaluateEasa(cases[0].field, cases[0].v, q).eta, 1.0);  // Hover: no direction.
}

TEST(EasaTest, FlyingTowardsAnObstacleCostsMoreThanFlyingAway) {
  const EasaParameters q;
  const DistanceSample s = Sample(0.6, {1, 0, 0});  // Obstacle in -x.
  const EasaValue towards = EvaluateEasa(s, {-2, 0, 0}, q), away = EvaluateEasa(s, {2, 0, 0}, q);
  EXPECT_GT(towards.eta, 1.85);
  EXPECT_LT(away.eta, 0.15);
  EXPECT_GT(towards.residual * towards.residual, 10 * away.residual * away.residual);
}

// The released code's form (degenerate_below > 0, absolute_gate): against
// the closed form eta F V, F = (c - d1)^2 for |c| < d1, V = (|v| - v_min)^2,
// and eta = 1 where |v| or |grad c| is below the threshold; never NaN.
TEST(EasaTest, TheReleasedCodesFormItsGateAndItsDegenerateBranch) {
  EasaParameters q;
  q.degenerate_below = 1e-3;
  q.absolute_gate = true;
  const auto sample = [](double c, const Eigen::Vector3d& g) {
    DistanceSample s;
    s.distance_m = c;
    s.gradient = g;
    s.hessian = Eigen::Vector3d(0.4, -0.2, 0.1).asDiagonal();
    return s;
  };
  const Eigen::Vector3d g(0.6, 0.8, 0.0);  // |g| = 1.
  const Eigen::Vector3d v(-1.5, 0.5, 0.2);
  const double c = 0.7, speed = v.norm();
  const double beta = v.dot(g) / speed;
  const double eta = 2.0 / (1.0 + std::exp(q.alpha * beta));
  const EasaValue e = EvaluateEasa(sample(c, g), v, q);
  EXPECT_NEAR(e.eta, eta, 1e-12);
  EXPECT_NEAR(e.residual * e.residual, eta * (c - 2.0) * (c - 2.0) * (speed - 0.1) * (speed - 0.1),
              1e-12);
  // Its gradient against central differences (the Hessian held fixed, as
  // the field's would be within a cell).
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    dv[k] = 1e-6;
    const double fd = (EvaluateEasa(sample(c, g), v + dv, q).residual -
                       EvaluateEasa(sample(c, g), v - dv, q).residual) /
                      2e-6;
    EXPECT_NEAR(e.d_velocity[k], fd, 1e-6) << k;
  }
  // Hover: eta = 1, V = v_min^2, the derivative with respect to v zero (the
  // released code divides 0 by 0 here).
  const EasaValue hover = EvaluateEasa(sample(c, g), Eigen::Vector3d::Zero(), q);
  EXPECT_EQ(hover.eta, 1.0);
  EXPECT_NEAR(hover.residual * hover.residual, (c - 2.0) * (c - 2.0) * 0.01, 1e-12);
  EXPECT_TRUE(hover.d_velocity.allFinite() && hover.d_position.allFinite());
  EXPECT_EQ(hover.d_velocity, Eigen::Vector3d::Zero());
  // A vanishing gradient (a corridor's medial axis): eta = 1 as well.
  EXPECT_EQ(EvaluateEasa(sample(c, Eigen::Vector3d(1e-4, 0, 0)), v, q).eta, 1.0);
  // The gate: no cost beyond d1 and deeper than -d1 inside an obstacle.
  EXPECT_EQ(EvaluateEasa(sample(2.1, g), v, q).residual, 0.0);
  EXPECT_EQ(EvaluateEasa(sample(-2.1, g), v, q).residual, 0.0);
  q.absolute_gate = false;
  EXPECT_GT(std::abs(EvaluateEasa(sample(-2.1, g), v, q).residual), 0.0);
}

// The batch is EvaluateEasa knot by knot, to the bit, in both forms: the
// MPCC's flights depend on its last bits. 37 knots (not a multiple of the
// batch's chunks), distances from inside an obstacle to beyond the
// threshold, hover and the medial axis among them.
TEST(EasaTest, TheBatchIsEvaluateEasaToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<DistanceSample> fields;
  std::vector<Eigen::Vector3d> velocities;
  for (int i = 0; i < 37; ++i) {
    DistanceSample s;
    s.distance_m = 1.5 * u(rng) + 1.0;  // -0.5 .. 2.5 m.
    s.gradient = i % 9 == 4 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(u(rng), u(rng), u(rng));
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) s.hessian(a, b) = s.hessian(b, a) = u(rng);
    fields.push_back(s);
    velocities.push_back(i % 7 == 3 ? Eigen::Vector3d::Zero()
                                    : Eigen::Vector3d(3 * u(rng), 3 * u(rng), u(rng)));
  }
  for (const double degenerate_below : {0.0, 1e-3}) {
    EasaParameters q;
    q.degenerate_below = degenerate_below;
    q.absolute_gate = degenerate_below > 0.0;
    std::vector<EasaValue> batch(fields.size());
    EvaluateEasaResiduals(fields.data(), velocities.data(), 37, q, batch.data());
    int near = 0;
    for (int i = 0; i < 37; ++i) {
      SCOPED_TRACE("knot " + std::to_string(i) + ", degenerate_below " +
                   std::to_string(degenerate_below));
      if (!(fields[i].distance_m < q.distance_threshold_m)) {
        EXPECT_EQ(batch[i].residual, 0.0);
        EXPECT_EQ(batch[i].d_position, Eigen::Vector3d::Zero());
        EXPECT_EQ(batch[i].d_velocity, Eigen::Vector3d::Zero());
        continue;
      }
      ++near;
      const EasaValue one = EvaluateEasa(fields[i], velocities[i], q);
      EXPECT_EQ(batch[i].residual, one.residual);
      EXPECT_EQ(batch[i].eta, one.eta);
      EXPECT_EQ(batch[i].beta, one.beta);
      EXPECT_EQ(batch[i].d_position, one.d_position);
      EXPECT_EQ(batch[i].d_velocity, one.d_velocity);
    }
    EXPECT_GT(near, 20);
    EXPECT_LT(near, 37);
  }
}

}  // namespace
}  // namespace eva::internal
