// eva's High-level MPCC (B-spline control points, Ceres) against the paper's
// formulation (condensed jerk inputs with the dense matrices of eq. (A), NLopt
// LD_LBFGS) on the same problems.
#include "condensed_mpcc_reference.h"

#include <gtest/gtest.h>

#include "eva/map/map_generators.h"
#include "eva/plan/reference_planner.h"

namespace eva {
namespace {

// The paper's 0.28 forest (seed 1) and eva's reference across it.
class CondensedMpccReferenceTest : public ::testing::Test {
 protected:
  CondensedMpccReferenceTest()
      : map(GenerateMap(MapKind::kForest, Density(0.28), "f.pcd")),
        esdf(Esdf::Compute(GeneratedMapGrid(map))),
        plan(PlanReference(esdf, map.scenario.start_m, map.scenario.goal_m, {})),
        field(esdf) {}
  void SetUp() override { ASSERT_TRUE(plan.ok()) << plan.astar.message; }
  static MapGeneratorOptions Density(double per_m2) {
    MapGeneratorOptions g;
    g.density_per_m2 = per_m2;
    return g;
  }
  const GeneratedMap map;
  const Esdf esdf;
  const ReferencePlan plan;
  const EsdfInterpolator field;
};

TEST_F(CondensedMpccReferenceTest, SameObjectiveAndTheSameOptimumOnForestProblems) {
  // Solved tightly: the test is about the two formulations, not the default
  // tolerance (the next test).
  HighLevelMpccOptions options;
  options.function_tolerance = 1e-8;
  options.max_iterations = 1000;
  // Bounded by iterations, not wall time: under the sanitizers a solve took
  // longer than the default 0.1 s and stopped above the optimum.
  options.max_time_s = 60.0;
  HighLevelMpcc mpcc(field, plan.reference, options);
  test::CondensedMpccReference reference(field, plan.reference, options);
  MpccState s;
  s.position_m = map.scenario.start_m;
  int compared = 0;
  for (int step = 0; step < 160; ++step) {
    const LocalPlanSummary summary = mpcc.Solve(s);
    if (step % 20 == 19) {
      // The same objective: the paper's formulation evaluated at eva's
      // solution gives eva's cost.
      std::vector<Eigen::Vector4d> u = mpcc.Jerks();
      const double at_eva = reference.Cost(s, u, nullptr);
      EXPECT_NEAR(at_eva, summary.final_cost, 1e-6 * (1.0 + summary.final_cost)) << "step " << step;
      // The same optimum: NLopt started from eva's solution finds no
      // meaningfully lower cost.
      const test::CondensedMpccReference::Result r = reference.Solve(s, &u);
      EXPECT_GT(r.final_cost, 0.99 * summary.final_cost) << "step " << step;
      ++compared;
    }
    s = mpcc.StateAtKnot(1);
  }
  EXPECT_EQ(compared, 8);
}

// At the default tolerance, on the problems of a flight through the 0.28
// forest (each solver warm-started from its own solutions, as in mpcc_bench),
// eva ends at a lower cost than the paper's formulation with NLopt and needs
// fewer evaluations of the objective. Measured: mean cost 54.11 against
// 54.71, 20.7 evaluations against 36.2 per solve; before the preconditioner
// (L-BFGS on the jerks) eva ended 2.6 % above NLopt's cost.
TEST_F(CondensedMpccReferenceTest, EvaEndsLowerThanNloptWithFewerEvaluations) {
  HighLevelMpccOptions options;
  options.max_time_s = 60.0;  // Bounded by iterations (sanitizers, loaded machines).
  HighLevelMpcc mpcc(field, plan.reference, options);
  test::CondensedMpccReference reference(field, plan.reference, options);
  std::vector<Eigen::Vector4d> jerks(options.horizon, Eigen::Vector4d::Zero());
  MpccState s;
  s.position_m = map.scenario.start_m;
  double eva_cost = 0.0, nlopt_cost = 0.0, eva_evaluations = 0.0, nlopt_evaluations = 0.0;
  int solves = 0;
  for (; solves < 1200 && (s.position_m - map.scenario.goal_m).norm() > 0.3; ++solves) {
    const LocalPlanSummary summary = mpcc.Solve(s);
    const test::CondensedMpccReference::Result r = reference.Solve(s, &jerks);
    eva_cost += summary.final_cost;
    eva_evaluations += summary.evaluations;
    nlopt_cost += r.final_cost;
    nlopt_evaluations += r.evaluations;
    jerks.erase(jerks.begin());
    jerks.push_back(jerks.back());
    s = mpcc.StateAtKnot(1);
  }
  ASSERT_GT(solves, 300);
  ASSERT_LT(solves, 1200);  // The flight reached the goal.
  EXPECT_LT(eva_cost, nlopt_cost);
  EXPECT_LT(eva_evaluations, 0.8 * nlopt_evaluations);
}

}  // namespace
}  // namespace eva
