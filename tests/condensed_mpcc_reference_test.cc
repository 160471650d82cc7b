// eva's High-level MPCC (B-spline control points, Ceres) against the paper's
// formulation (condensed jerk inputs with the dense matrices of eq. (A), NLopt
// LD_LBFGS) on the same problems.
#include "condensed_mpcc_reference.h"

#include <gtest/gtest.h>

#include "eva/map/map_generators.h"
#include "eva/plan/reference_planner.h"

namespace eva {
namespace {

TEST(CondensedMpccReferenceTest, SameObjectiveAndTheSameOptimumOnForestProblems) {
  MapGeneratorOptions g;
  g.density_per_m2 = 0.28;
  const GeneratedMap map = GenerateMap(MapKind::kForest, g, "f.pcd");
  const Esdf esdf = Esdf::Compute(GeneratedMapGrid(map));
  const ReferencePlan plan = PlanReference(esdf, map.scenario.start_m, map.scenario.goal_m, {});
  ASSERT_TRUE(plan.ok());
  const EsdfInterpolator field(esdf);
  // Solved tightly: the test is about the two formulations, not the default
  // tolerance (at 1e-4 eva stops a few percent above the optimum; mpcc_bench).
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
    const HighLevelMpccSummary summary = mpcc.Solve(s);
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

}  // namespace
}  // namespace eva
