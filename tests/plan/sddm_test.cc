// The SDDM baseline's pieces against independent references: the damped
// error's transition against numerical integration, the closed-form
// trajectory bound against a fine numerical maximization in the three
// damping cases, the Q-distance index against brute force over all
// obstacles, and the governor's contract (on the path, within its speed
// limit, halting when Delta E <= 0, the robot inside its bound).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "eva/plan/damped_error_bound.h"
#include "eva/plan/directional_metric.h"
#include "eva/plan/obstacle_distance_index.h"
#include "eva/plan/sddm_governor.h"
#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

struct Gains {
  const char* name;
  double kp, kd;
};
// lambda = kd / 2 against sqrt(kp): under-, critically and overdamped (the
// authors' defaults k_v = 1, zeta = 2 sqrt(2) are the critical case).
const Gains kCases[] = {
    {"under", 2.0, 1.0}, {"critical", 2.0, 2.0 * std::sqrt(2.0)}, {"over", 2.0, 5.0}};

// e'' = -kp e - kd e' by RK4 with a small step: the reference for phi, psi.
void Integrate(double kp, double kd, double t, Eigen::Vector2d* state) {
  const int steps = 20000;
  const double h = t / steps;
  const auto f = [&](const Eigen::Vector2d& s) {
    return Eigen::Vector2d(s[1], -kp * s[0] - kd * s[1]);
  };
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector2d k1 = f(*state), k2 = f(*state + h / 2 * k1), k3 = f(*state + h / 2 * k2),
                          k4 = f(*state + h * k3);
    *state += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

TEST(DampedErrorBound, TransitionMatchesNumericalIntegration) {
  for (const Gains& g : kCases) {
    for (double t : {0.05, 0.7, 3.0}) {
      const DampedErrorTransition m = TransitionAt(g.kp, g.kd, t);
      Eigen::Vector2d from_position(1.0, 0.0), from_velocity(0.0, 1.0);
      Integrate(g.kp, g.kd, t, &from_position);
      Integrate(g.kp, g.kd, t, &from_velocity);
      EXPECT_NEAR(m.phi, from_position[0], 1e-9) << g.name << " t " << t;
      EXPECT_NEAR(m.phi_dot, from_position[1], 1e-9) << g.name << " t " << t;
      EXPECT_NEAR(m.psi, from_velocity[0], 1e-9) << g.name << " t " << t;
      EXPECT_NEAR(m.psi_dot, from_velocity[1], 1e-9) << g.name << " t " << t;
    }
  }
}

TEST(DampedErrorBound, PeakEnergyMatchesFineNumericalMaximum) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const DirectionalMetric metric;
  for (const Gains& g : kCases) {
    int interior_peaks = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d e0(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d v0 = 3.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      const Eigen::Matrix3d q =
          metric.Matrix(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
      double numeric = 0.0;
      for (int i = 0; i <= 40000; ++i) {  // t in [0, 20] s, every 0.5 ms.
        const DampedErrorTransition m = TransitionAt(g.kp, g.kd, i * 5e-4);
        const Eigen::Vector3d e = m.phi * e0 + m.psi * v0;
        numeric = std::max(numeric, e.dot(q * e));
      }
      const double closed = PeakEnergy(g.kp, g.kd, e0, v0, q);
      // The closed form is the true maximum: never below the sampled one,
      // and above it by no more than the sampling can miss.
      EXPECT_GE(closed, numeric * (1.0 - 1e-12)) << g.name << " trial " << trial;
      EXPECT_LE(closed, numeric * (1.0 + 1e-5)) << g.name << " trial " << trial;
      interior_peaks += closed > e0.dot(q * e0) * (1.0 + 1e-6);
    }
    EXPECT_GT(interior_peaks, 50) << g.name;  // Not only t = 0.
  }
}

TEST(DirectionalMetric, EigenvaluesAlongAndAcross) {
  const DirectionalMetric metric;  // c1 = 1, c2 = 4.
  const Eigen::Vector3d d(1.0, 2.0, -0.5);
  const Eigen::Matrix3d q = metric.Matrix(d);
  EXPECT_NEAR((q * d - 1.0 * d).norm(), 0.0, 1e-12);
  const Eigen::Vector3d across = d.cross(Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_NEAR((q * across - 4.0 * across).norm(), 0.0, 1e-12);
  EXPECT_EQ(metric.Matrix(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
}

TEST(ObstacleDistanceIndex, MatchesBruteForceOverAllObstacles) {
  const OccupancyGrid grid = test::RandomGrid({40, 30, 20}, 0.1, 0.01, 3);
  const GridSpec& spec = grid.spec();
  std::vector<Eigen::Vector3d> obstacles;
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
    if (grid.IsOccupied(i)) obstacles.push_back(spec.Centre(spec.VoxelOfIndex(i)));
  }
  ASSERT_GT(obstacles.size(), 100u);
  std::vector<Eigen::Vector3f> float_obstacles;
  for (const Eigen::Vector3d& o : obstacles) float_obstacles.push_back(o.cast<float>());
  ObstacleDistanceIndex index(0.3);
  index.Rebuild(grid);
  EXPECT_EQ(index.size(), static_cast<int64_t>(obstacles.size()));
  const DirectionalMetric metric;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal;
  const Eigen::Vector3d lo = spec.origin_m - Eigen::Vector3d::Constant(0.5);
  const Eigen::Vector3d extent = spec.MaxCorner() - spec.origin_m + Eigen::Vector3d::Constant(1.0);
  int limited = 0;
  int64_t checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Points inside and around the grid.
    const Eigen::Vector3d p = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(extent);
    const Eigen::Matrix3d q = metric.Matrix(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    const double range = trial % 3 == 0 ? 0.4 : 10.0;
    double q_best = INFINITY, e_best = INFINITY;
    for (const Eigen::Vector3d& o : obstacles) {
      const Eigen::Vector3d d = p - o;
      if (d.norm() > range) continue;
      q_best = std::min(q_best, std::sqrt(d.dot(q * d)));
      e_best = std::min(e_best, d.norm());
    }
    const ObstacleDistance r = index.Query(p, q, metric.smallest_eigenvalue(), range);
    ASSERT_EQ(r.found, std::isfinite(e_best)) << trial;
    if (!r.found) {
      ++limited;
      EXPECT_DOUBLE_EQ(r.q_distance_m, range);
      continue;
    }
    EXPECT_NEAR(r.euclidean_distance_m, e_best, 1e-6) << trial;
    EXPECT_NEAR(r.q_distance_m, std::min(q_best, range), 1e-6) << trial;
#ifndef EIGEN_VECTORIZE_AVX  // (Eigen's own association with two doubles a packet.)
    // To the bit: the index keeps the centres as floats and takes the
    // minima of the Eigen expressions below (in any order of the points).
    double e2_exact = INFINITY, q2_exact = INFINITY;
    for (const Eigen::Vector3f& o : float_obstacles) {
      const Eigen::Vector3d d = p - o.cast<double>();
      if (d.squaredNorm() > range * range) continue;
      e2_exact = std::min(e2_exact, d.squaredNorm());
      q2_exact = std::min(q2_exact, d.dot(q * d));
    }
    EXPECT_EQ(r.euclidean_distance_m, std::sqrt(e2_exact)) << trial;
    EXPECT_EQ(r.q_distance_m,
              std::min(std::sqrt(q2_exact), std::sqrt(metric.smallest_eigenvalue()) * range))
        << trial;
#endif
    checked += r.points_checked;
    // The Euclidean query: the same minimum, to the bit, as the general
    // query in the identity norm.
    const ObstacleDistance e = index.EuclideanQuery(p, range);
    const ObstacleDistance i = index.Query(p, Eigen::Matrix3d::Identity(), 1.0, range);
    ASSERT_TRUE(e.found) << trial;
    EXPECT_NEAR(e.euclidean_distance_m, e_best, 1e-6) << trial;
    EXPECT_EQ(e.euclidean_distance_m, i.euclidean_distance_m) << trial;
    EXPECT_EQ(e.q_distance_m, e.euclidean_distance_m) << trial;
    EXPECT_LE(e.points_checked, i.points_checked) << trial;
  }
  EXPECT_GT(limited, 0);
  // It prunes, in Q by the bound along Q's eigenvectors: 613 points checked
  // here (of 67 200), 1491 with only q_min times the distance to the box.
  EXPECT_LT(checked, 300 * static_cast<int64_t>(obstacles.size()) / 80);
}

// A straight reference along x at y = z = 1, 20 m long, sampled every 0.05 s.
ReferenceTrajectory StraightReference(double speed_mps) {
  std::vector<Eigen::Vector3d> knots;
  for (int i = 0; i * 0.05 * speed_mps <= 20.0; ++i) {
    knots.emplace_back(i * 0.05 * speed_mps, 1.0, 1.0);
  }
  return ReferenceTrajectory(knots, 0.05);
}

OccupancyGrid EmptyGrid() {
  GridSpec spec;
  spec.origin_m = Eigen::Vector3d(-1.0, -1.0, 0.0);
  spec.resolution_m = 0.1;
  spec.dims = Eigen::Vector3i(230, 40, 30);
  return OccupancyGrid(spec);
}

// Flies the governor's own plan: each solve from the plan's knot 1.
struct Closed {
  std::vector<MpccKnotSample> flown;
  std::vector<SddmStep> steps;
};
Closed FlyGovernor(SddmGovernor* governor, int solves) {
  Closed out;
  MpccState state;
  state.position_m = Eigen::Vector3d(0.0, 1.0, 1.0);
  for (int i = 0; i < solves; ++i) {
    governor->Solve(state);
    const MpccKnotSample k = governor->Horizon()[1];
    out.flown.push_back(governor->Horizon()[0]);
    out.steps.push_back(governor->steps()[0]);
    state.position_m = k.position_m;
    state.velocity_mps = k.velocity_mps;
    state.theta_s = k.theta_s;
  }
  return out;
}

// Update after voxels were added (as sensing adds them) answers every query
// exactly as an index rebuilt from scratch, with the same points checked;
// after a voxel was freed it rebuilds, and answers as a rebuilt index too.
TEST(ObstacleDistanceIndex, UpdateAnswersAsARebuiltIndex) {
  OccupancyGrid grid = test::RandomGrid({40, 30, 20}, 0.1, 0.005, 4);
  ObstacleDistanceIndex updated(0.3);
  updated.Rebuild(grid);
  const DirectionalMetric metric;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int64_t> voxel(0, grid.spec().NumVoxels() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> normal;
  const auto same_answers = [&](const ObstacleDistanceIndex& a, const ObstacleDistanceIndex& b) {
    ASSERT_EQ(a.size(), b.size());
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector3d p =
          grid.spec().origin_m + Eigen::Vector3d(4 * u(rng), 3 * u(rng), 2 * u(rng));
      const Eigen::Matrix3d q =
          metric.Matrix(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
      const ObstacleDistance x = a.Query(p, q, metric.smallest_eigenvalue(), 2.0);
      const ObstacleDistance y = b.Query(p, q, metric.smallest_eigenvalue(), 2.0);
      ASSERT_EQ(x.found, y.found);
      ASSERT_EQ(x.q_distance_m, y.q_distance_m);
      ASSERT_EQ(x.euclidean_distance_m, y.euclidean_distance_m);
      ASSERT_EQ(x.points_checked, y.points_checked);
    }
  };
  for (int step = 0; step < 5; ++step) {
    for (int k = 0; k < 300; ++k) grid.SetOccupied(voxel(rng));
    updated.Update(grid);
    ObstacleDistanceIndex rebuilt(0.3);
    rebuilt.Rebuild(grid);
    same_answers(updated, rebuilt);
  }
  int64_t freed = 0;
  while (!grid.IsOccupied(freed)) ++freed;
  grid.SetOccupied(freed, false);
  updated.Update(grid);
  ObstacleDistanceIndex rebuilt(0.3);
  rebuilt.Rebuild(grid);
  EXPECT_EQ(updated.size(), grid.CountOccupied());
  same_answers(updated, rebuilt);
}

TEST(SddmGovernor, StaysOnThePathWithinItsSpeedAndBound) {
  OccupancyGrid grid = EmptyGrid();
  // A pillar beside the path (0.6 m from it) at x = 8 m.
  for (int k = 0; k < 30; ++k) grid.SetOccupied(grid.spec().VoxelOf({8.0, 1.65, 0.05 + 0.1 * k}));
  const ReferenceTrajectory reference = StraightReference(2.0);
  SddmOptions options;
  SddmGovernor governor(grid, reference, options);
  const Closed c = FlyGovernor(&governor, 300);  // 15 s.
  double previous_theta = 0.0, max_speed = 0.0;
  for (size_t i = 0; i < c.flown.size(); ++i) {
    const MpccKnotSample& k = c.flown[i];
    EXPECT_GE(k.theta_s, previous_theta - 1e-12);  // The governor only advances,
    EXPECT_LE(k.theta_s, reference.duration_s());  // along the reference,
    if (i > 0) {                                   // at most max_speed_mps.
      const double moved =
          (reference.Position(k.theta_s) - reference.Position(previous_theta)).norm();
      EXPECT_LE(moved, options.max_speed_mps * options.dt_s + 1e-9);
    }
    previous_theta = k.theta_s;
    max_speed = std::max(max_speed, k.velocity_mps.norm());
    // The robot stays clear of the pillar (its centre-to-centre distance).
    EXPECT_GT(k.distance_m, 0.0) << "t " << k.t_s;
    // While the governor moves, its margin covers the robot's bound.
    if (!c.steps[i].halted) {
      EXPECT_GT(c.steps[i].energy_margin, 0.0);
    }
  }
  EXPECT_GT(max_speed, 2.5);  // It does fly at speed in the open,
  EXPECT_LE(max_speed, options.max_speed_mps * 1.05);
  EXPECT_LT((c.flown.back().position_m - reference.knots().back()).norm(), 0.2);  // and arrives.
}

TEST(SddmGovernor, HaltsBeforeAWallAcrossThePath) {
  OccupancyGrid grid = EmptyGrid();
  const GridSpec& spec = grid.spec();
  for (int j = 0; j < spec.dims.y(); ++j) {  // A wall at x = 6 m.
    for (int k = 0; k < spec.dims.z(); ++k) grid.SetOccupied({70, j, k});
  }
  const ReferenceTrajectory reference = StraightReference(2.0);
  SddmOptions options;
  SddmGovernor governor(grid, reference, options);
  const Closed c = FlyGovernor(&governor, 400);  // 20 s.
  const double wall_x = spec.Centre({70, 0, 0}).x();
  double closest_m = INFINITY;
  for (const MpccKnotSample& k : c.flown)
    closest_m = std::min(closest_m, wall_x - k.position_m.x());
  EXPECT_GT(closest_m, 0.0);           // Never reaches the wall,
  EXPECT_TRUE(c.steps.back().halted);  // the governor has stopped,
  const double final_theta = c.flown.back().theta_s;
  EXPECT_NEAR(c.flown[c.flown.size() - 50].theta_s, final_theta, 1e-9);  // and stays stopped
  EXPECT_LT(c.flown.back().velocity_mps.norm(), 0.05);                   // with the robot.
  // The halted governor's d_Q cannot cover its bound (Delta E <= 0 there).
  EXPECT_LE(c.steps.back().energy_margin, 0.0);
  EXPECT_LT(wall_x - reference.Position(final_theta).x(), 1.0);  // It got close, though.
}

TEST(SddmGovernor, GoalPointLiesOnTheEllipsoid) {
  OccupancyGrid grid = EmptyGrid();
  grid.SetOccupied(grid.spec().VoxelOf({5.0, 1.0, 1.0}));  // On the path ahead.
  const ReferenceTrajectory reference = StraightReference(2.0);
  SddmGovernor governor(grid, reference, SddmOptions{});
  const Eigen::Vector3d robot(1.0, 1.2, 1.0), velocity(0.5, 0.0, 0.0);
  const double theta = 0.6;  // Governor at x = 1.2 m.
  const SddmStep step = governor.Evaluate(robot, velocity, theta);
  ASSERT_FALSE(step.halted);
  const Eigen::Vector3d governor_m = reference.Position(theta);
  const Eigen::Matrix3d q = DirectionalMetric{}.Matrix(governor_m - robot);
  const Eigen::Vector3d d = reference.Position(step.goal_theta_s) - governor_m;
  EXPECT_NEAR(d.dot(q * d), step.energy_margin, 1e-9);
  EXPECT_GT(step.goal_theta_s, theta);
}

}  // namespace
}  // namespace eva
