#include "eva/plan/low_level_mpc.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "eva/common/error.h"
#include "eva/map/map_generators.h"
#include "eva/map/map_loader.h"
#include "eva/plan/reference_planner.h"
#include "test_util.h"

namespace eva {
namespace {

TEST(LowLevelMpcTest, WithoutObstaclesItSolvesTheQuadraticProblemInClosedForm) {
  // Far from any obstacle the collision term is inactive and the problem is
  // linear least squares: (kappa_1 S + kappa_3 D^T D / dt^2) p = kappa_1 S g,
  // S selecting the free knots p_1..p_M, D the second difference with p_0 = g_0 fixed.
  const GridSpec spec = GridSpec::FromBounds({-1, -1, -1}, {9, 3, 3}, 0.1);
  OccupancyGrid grid(spec);
  grid.SetOccupied(spec.VoxelOf({8.8, 2.8, 2.8}));
  const Esdf esdf = Esdf::Compute(grid);
  const EsdfInterpolator interp(esdf);
  std::vector<Eigen::Vector3d> guide;
  for (int i = 0; i <= 40; ++i) guide.emplace_back(0.1 * i, 0.3 * ((i / 5) % 2), 0.5 + 0.01 * i);
  LowLevelMpcOptions options;
  options.function_tolerance = 1e-12;  // Solve to the optimum, not to the default tolerance.
  LowLevelMpcSummary summary;
  const ReferenceTrajectory ref = SolveLowLevelMpc(interp, guide, options, &summary);
  ASSERT_TRUE(summary.converged) << summary.termination;
  EXPECT_EQ(summary.collision_cost, 0.0);

  const int m = 40;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, m);  // Over p_1..p_m, per axis.
  const double ks = options.smoothness_weight / (options.dt_s * options.dt_s);
  for (int i = 0; i < m; ++i) h(i, i) += options.similarity_weight;
  // Rows i = 1..m-1 of D: p_{i+1} - 2 p_i + p_{i-1}; index j of p_j is j - 1.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m - 1, m);
  Eigen::VectorXd d0 = Eigen::VectorXd::Zero(m - 1);  // Coefficient of the fixed p_0.
  for (int i = 1; i <= m - 1; ++i) {
    if (i - 1 >= 1)
      d(i - 1, i - 2) = 1.0;
    else
      d0(i - 1) = 1.0;
    d(i - 1, i - 1) = -2.0;
    d(i - 1, i) = 1.0;
  }
  h += ks * d.transpose() * d;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd g(m);
    for (int i = 0; i < m; ++i) g(i) = guide[i + 1][axis];
    const Eigen::VectorXd rhs =
        options.similarity_weight * g - ks * d.transpose() * (d0 * guide[0][axis]);
    const Eigen::VectorXd p = h.ldlt().solve(rhs);
    for (int i = 0; i < m; ++i)
      EXPECT_NEAR(ref.knots()[i + 1][axis], p(i), 1e-7) << axis << " " << i;
  }
}

OccupancyGrid ForestGrid(double density, uint32_t seed, Scenario* scenario) {
  MapGeneratorOptions o;
  o.density_per_m2 = density;
  o.seed = seed;
  const GeneratedMap map = GenerateMap(MapKind::kForest, o, "f.pcd");
  *scenario = map.scenario;
  return GeneratedMapGrid(map);
}

void ExpectGoodReference(const ReferencePlan& plan, const ReferencePlannerOptions& options,
                         const std::string& what) {
  ASSERT_TRUE(plan.ok()) << what << ": " << plan.astar.message;
  EXPECT_TRUE(plan.mpc.converged) << what << ": " << plan.mpc.termination;
  EXPECT_LT(plan.mpc.final_cost, plan.mpc.initial_cost) << what;
  // Collision-free with the clearance it was asked for, sampled every 2.5 cm.
  EXPECT_TRUE(plan.clearance_reached) << what;
  EXPECT_GE(plan.reference_min_clearance_m, options.reference_clearance_m) << what;
  // The guide keeps A*'s clearance at voxel centres; between them the
  // interpolated field may be up to half a voxel diagonal closer.
  EXPECT_GE(plan.guide_min_clearance_m, options.astar.clearance_m - 0.5 * std::sqrt(3.0) * 0.1)
      << what;
  // Close to the guide: within 0.4 m everywhere.
  double max_offset = 0.0;
  for (size_t i = 0; i < plan.guide.points.size(); ++i) {
    max_offset = std::max(max_offset, (plan.reference.knots()[i] - plan.guide.points[i]).norm());
  }
  EXPECT_LT(max_offset, 0.4) << what;
  EXPECT_EQ(plan.reference.knots().front(), plan.guide.points.front());
  EXPECT_NEAR(plan.reference.duration_s(), options.mpc.dt_s * (plan.guide.points.size() - 1),
              1e-12);
}

TEST(LowLevelMpcTest, ForestsOfEveryPaperDensityGiveCollisionFreeReferences) {
  ReferencePlannerOptions options;
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    for (uint32_t seed : {1u, 2u, 3u}) {
      Scenario scenario;
      const OccupancyGrid grid = ForestGrid(density, seed, &scenario);
      const Esdf esdf = Esdf::Compute(grid);
      const ReferencePlan plan = PlanReference(esdf, scenario.start_m, scenario.goal_m, options);
      ExpectGoodReference(plan, options,
                          "density " + std::to_string(density) + " seed " + std::to_string(seed));
    }
  }
}

// eva's Levenberg-Marquardt does Ceres' arithmetic (the oracle): on the
// references of every paper density, whole and cropped at 10 m as the
// replanning loop plans them, the same iterations, termination, costs and
// knots, to the bit.
TEST(LowLevelMpcTest, EvasSolverGivesCeresReferencesToTheBit) {
  int compared = 0;
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    for (uint32_t seed : {1u, 2u}) {
      Scenario scenario;
      const Esdf esdf = Esdf::Compute(ForestGrid(density, seed, &scenario));
      for (double local_range_m : {0.0, 10.0}) {
        ReferencePlannerOptions options;
        options.astar.heuristic_weight = 2.0;
        options.local_range_m = local_range_m;
        const std::string what = "density " + std::to_string(density) + " seed " +
                                 std::to_string(seed) + " range " + std::to_string(local_range_m);
        options.mpc.solver = LowLevelMpcSolver::kCeres;
        const ReferencePlan ceres = PlanReference(esdf, scenario.start_m, scenario.goal_m, options);
        options.mpc.solver = LowLevelMpcSolver::kEva;
        const ReferencePlan eva = PlanReference(esdf, scenario.start_m, scenario.goal_m, options);
        ASSERT_TRUE(ceres.ok() && eva.ok()) << what;
        EXPECT_EQ(eva.mpc.iterations, ceres.mpc.iterations) << what;
        EXPECT_EQ(eva.mpc.termination, ceres.mpc.termination) << what;
        EXPECT_EQ(eva.clearance_retries, ceres.clearance_retries) << what;
        EXPECT_EQ(eva.mpc.initial_cost, ceres.mpc.initial_cost) << what;
        EXPECT_EQ(eva.mpc.final_cost, ceres.mpc.final_cost) << what;
        ASSERT_EQ(eva.reference.knots().size(), ceres.reference.knots().size()) << what;
        int differing = 0;
        for (size_t i = 0; i < eva.reference.knots().size(); ++i) {
          differing += eva.reference.knots()[i] != ceres.reference.knots()[i];
        }
        EXPECT_EQ(differing, 0) << what;
        compared += eva.mpc.iterations > 1;
      }
    }
  }
  EXPECT_GE(compared, 12);  // Most of them took several steps.
}

TEST(LowLevelMpcTest, KumarRoboticsForestGivesACollisionFreeReference) {
  const LoadedMap map = LoadMap(test::SourcePath("maps/kr_forest_70.pcd"));
  const Esdf esdf = Esdf::Compute(map.grid);
  // Free points near two opposite corners, at mid height.
  const GridSpec& spec = map.grid.spec();
  const auto free_near = [&](const Eigen::Vector3d& p) {
    for (double r = 0.0; r < 6.0; r += 0.1)
      for (double a = 0.0; a < 6.3; a += 0.3) {
        const Eigen::Vector3d q = p + r * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
        if (spec.Contains(spec.VoxelOf(q)) && esdf.At(spec.VoxelOf(q)) > 0.6) return q;
      }
    ADD_FAILURE() << "no free point near " << p.transpose();
    return p;
  };
  const double z = spec.origin_m.z() + 0.5 * (spec.MaxCorner().z() - spec.origin_m.z());
  const Eigen::Vector3d start = free_near({spec.origin_m.x() + 2, spec.origin_m.y() + 2, z});
  const Eigen::Vector3d goal = free_near({spec.MaxCorner().x() - 2, spec.MaxCorner().y() - 2, z});
  ReferencePlannerOptions options;
  const ReferencePlan plan = PlanReference(esdf, start, goal, options);
  ExpectGoodReference(plan, options, "kr_forest_70");
  EXPECT_GT(plan.guide.length_m, 25.0);
}

TEST(LowLevelMpcTest, InvalidOptionsAreRefused) {
  const GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {1, 1, 1}, 0.1);
  OccupancyGrid grid(spec);
  grid.SetOccupied({5, 5, 5});
  const Esdf esdf = Esdf::Compute(grid);
  const EsdfInterpolator interp(esdf);
  LowLevelMpcOptions o;
  o.dt_s = 0.0;
  EXPECT_THROW(SolveLowLevelMpc(interp, {{0.1, 0.1, 0.1}}, o, nullptr), Error);
  o = LowLevelMpcOptions();
  o.smoothness_weight = -1.0;
  EXPECT_THROW(SolveLowLevelMpc(interp, {{0.1, 0.1, 0.1}}, o, nullptr), Error);
  EXPECT_THROW(SolveLowLevelMpc(interp, {}, LowLevelMpcOptions(), nullptr), Error);
  EXPECT_THROW(SolveLowLevelMpc(interp, {{0.1, std::nan(""), 0.1}}, LowLevelMpcOptions(), nullptr),
               Error);
}

TEST(ReferenceTrajectoryTest, IsTheFirstOrderModelsTrajectory) {
  const ReferenceTrajectory r({{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.2, 0}}, 0.05);
  EXPECT_DOUBLE_EQ(r.duration_s(), 0.1);
  EXPECT_TRUE(r.Position(0.025).isApprox(Eigen::Vector3d(0.05, 0, 0)));
  EXPECT_TRUE(r.Position(0.075).isApprox(Eigen::Vector3d(0.1, 0.1, 0)));
  EXPECT_TRUE(r.Derivative(0.01).isApprox(Eigen::Vector3d(2.0, 0, 0)));
  EXPECT_TRUE(r.Derivative(0.06).isApprox(Eigen::Vector3d(0, 4.0, 0)));
  EXPECT_EQ(r.Position(-1.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(r.Position(5.0), Eigen::Vector3d(0.1, 0.2, 0));
  EXPECT_EQ(r.Derivative(5.0), Eigen::Vector3d::Zero());
  // At the knots: the segment to the right, the last one at the end, where
  // the position is the last knot exactly.
  EXPECT_TRUE(r.Derivative(0.05).isApprox(Eigen::Vector3d(0, 4.0, 0)));
  EXPECT_TRUE(r.Derivative(0.1).isApprox(Eigen::Vector3d(0, 4.0, 0)));
  EXPECT_EQ(r.Position(0.1), Eigen::Vector3d(0.1, 0.2, 0));
  EXPECT_TRUE(r.Derivative(0.0).isApprox(Eigen::Vector3d(2.0, 0, 0)));
  EXPECT_EQ(r.Derivative(-1.0), Eigen::Vector3d::Zero());
  const ReferenceTrajectory::Point nan = r.At(std::nan(""));
  EXPECT_EQ(nan.position_m, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(nan.derivative_mps, Eigen::Vector3d::Zero());
  EXPECT_NEAR(r.LengthM(), 0.3, 1e-12);
  EXPECT_THROW(ReferenceTrajectory({}, 0.05), Error);
}

}  // namespace
}  // namespace eva
