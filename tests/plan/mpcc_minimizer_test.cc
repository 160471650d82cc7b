// mpcc.minimizer: eva's L-BFGS against Ceres' GradientProblemSolver on the
// same preconditioned problems, those of mpcc_bench (forests at four
// densities, with and without EASA, every solve of a receding-horizon
// flight, each minimizer warm-started from its own previous solution).
#include <gtest/gtest.h>

#include <cmath>

#include "eva/common/error.h"
#include "mpcc_bench_problems.h"

namespace eva {
namespace {

// Warm starts make each minimizer's problems its own after the first solve,
// and a solve stops at a relative cost change of 1e-4, where the two differ
// by their line searches' details: single solves differ (median 0.1 to
// 1.4 % per row, measured), the costs over a flight do not, and neither is
// lower on the whole.
TEST(MpccMinimizerTest, CeresReachesEvasCostOnTheBenchProblems) {
  int rows = 0;
  double ours_total = 0.0, oracle_total = 0.0;
  test::ForEachMpccBenchRow(
      [&](const test::MpccBenchRow& row) {
        ++rows;
        // No time limit: the minimizers are compared, not this machine's
        // speed (under the sanitizers a solve can exceed the default 0.1 s,
        // stop early and, warm-starting the next ones, skew a whole flight).
        HighLevelMpccOptions options = row.options;
        options.max_time_s = 60.0;
        HighLevelMpcc ours(*row.field, *row.reference, options);
        HighLevelMpccOptions ceres_options = options;
        ceres_options.minimizer = MpccMinimizer::kCeres;
        HighLevelMpcc oracle(*row.field, *row.reference, ceres_options);
        double ours_cost = 0.0, oracle_cost = 0.0, worst_solve = 0.0;
        int solves = 0, ceres_converged = 0;
        test::FlyMpccBenchRow(row, &ours, [&](const MpccState& s) {
          const LocalPlanSummary a = ours.Solve(s);
          const LocalPlanSummary b = oracle.Solve(s);
          ASSERT_TRUE(a.usable() && b.usable()) << a.message << " / " << b.message;
          ours_cost += a.final_cost;
          oracle_cost += b.final_cost;
          worst_solve = std::max(
              worst_solve, std::abs(a.final_cost - b.final_cost) / std::max(a.final_cost, 1e-9));
          ceres_converged += b.status == LocalPlanStatus::kConverged;
          ++solves;
        });
        const std::string name = "density " + std::to_string(row.density_per_m2) +
                                 (row.options.use_easa ? ", EASA" : ", no EASA");
        ASSERT_GT(solves, 100) << name;
        // The mean cost over each flight: within 0.5 % (measured: 0.3 %).
        EXPECT_NEAR(oracle_cost / ours_cost, 1.0, 5e-3) << name << ", " << solves << " solves";
        ours_total += ours_cost;
        oracle_total += oracle_cost;
        EXPECT_GT(ceres_converged, solves * 9 / 10) << name;
        std::printf(
            "%s: %d solves, mean cost eva %.4f, ceres %.4f (ratio %.5f), worst solve %.2f %%\n",
            name.c_str(), solves, ours_cost / solves, oracle_cost / solves, oracle_cost / ours_cost,
            100.0 * worst_solve);
      },
      [](double density, const std::string& message) {
        ADD_FAILURE() << "no reference at density " << density << ": " << message;
      });
  EXPECT_EQ(rows, 8);
  // Over all the bench's solves: within 0.1 %.
  EXPECT_NEAR(oracle_total / ours_total, 1.0, 1e-3);
  std::printf("all rows: total cost ceres / eva %.5f\n", oracle_total / ours_total);
}

TEST(MpccMinimizerTest, CeresHasNoEvaluationLimit) {
  HighLevelMpccOptions o;
  o.minimizer = MpccMinimizer::kCeres;
  o.max_evaluations = 200;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_evaluations must be 0"), std::string::npos) << error;
  EXPECT_EQ(ParseMpccMinimizer("ceres"), MpccMinimizer::kCeres);
  EXPECT_EQ(MpccMinimizerName(MpccMinimizer::kEva), "eva");
  EXPECT_THROW(ParseMpccMinimizer("nlopt"), Error);
}

}  // namespace
}  // namespace eva
