// High-level MPCC solve times in a receding-horizon flight across the paper's
// 40 x 5 m forests (seed 1; reference from eva's A* + Low-level MPC; ideal
// vehicle: every 0.05 s the vehicle reaches the plan's first knot and the
// MPCC is solved again, warm-started), with and without EASA, one thread.
// On every problem of the flight, four solvers, each warm-started from its
// own previous solution:
//   eva    the library's solver at its defaults;
//   Ceres  the same problem minimized by ceres::GradientProblemSolver
//          (mpcc.minimizer: ceres), the oracle eva's minimizer follows;
//   NLopt  the paper's own formulation (condensed jerk inputs, dense eq. (A),
//          NLopt LD_LBFGS; tests/plan/condensed_mpcc_reference.h) at the paper's
//          tolerance (ftol_rel 1e-4, the same as eva's default);
//   NLopt tight  the same at a tighter tolerance (5e-5, or the first
//          argument): what the paper's formulation needs to reach eva's cost.
// Prints, for each, the median, p99 and max solve time, the mean final cost
// and evaluations per solve, and the ratios of the medians to eva's.
//
//   build/tests/bench/mpcc_bench [TIGHT_TOLERANCE]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "condensed_mpcc_reference.h"
#include "mpcc_bench_problems.h"

namespace {

struct Times {
  std::vector<double> ms;
  double cost = 0.0;
  double evaluations = 0.0;  // Of the objective and its gradient, summed.
  void Add(double solve_ms, double final_cost, int evaluations_of_solve) {
    ms.push_back(solve_ms);
    cost += final_cost;
    evaluations += evaluations_of_solve;
  }
  // Call once all solves are in.
  double Median() {
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  }
  void Print() {
    const double n = static_cast<double>(ms.size());
    const double median = Median();
    std::printf(" | %6.3f / %6.3f / %6.3f, %8.3f, %5.1f", median, ms[ms.size() * 99 / 100],
                ms.back(), cost / n, evaluations / n);
  }
};

// The paper's formulation solved along the flight, warm-started by shifting
// its own solution one step.
struct PaperSolver {
  eva::test::CondensedMpccReference solver;
  std::vector<Eigen::Vector4d> jerks;
  Times times;
  PaperSolver(const eva::EsdfInterpolator& field, const eva::ReferenceTrajectory& reference,
              const eva::HighLevelMpccOptions& options)
      : solver(field, reference, options), jerks(options.horizon, Eigen::Vector4d::Zero()) {}
  void Solve(const eva::MpccState& s) {
    const auto r = solver.Solve(s, &jerks);
    times.Add(r.solve_ms, r.final_cost, r.evaluations);
    jerks.erase(jerks.begin());
    jerks.push_back(jerks.back());
  }
};

}  // namespace

int main(int argc, char** argv) {
  const double tight_tolerance = argc > 1 ? std::atof(argv[1]) : 5e-5;
  if (!(tight_tolerance > 0.0)) {
    std::fprintf(stderr, "usage: mpcc_bench [TIGHT_TOLERANCE > 0]\n");
    return 2;
  }
  std::printf("%-8s %-5s %6s | %-38s | %-38s | %-38s | %-38s | %s | %s | %s | %s\n", "density",
              "EASA", "solves", "eva: median / p99 / max ms, cost, evals",
              "Ceres: median / p99 / max ms, cost, evals",
              "NLopt: median / p99 / max ms, cost, evals",
              "NLopt tight: median / p99 / max, cost, evals", "Ceres/eva", "NLopt/eva",
              "NLopt tight/eva", "flight s");
  eva::test::ForEachMpccBenchRow(
      [&](const eva::test::MpccBenchRow& row) {
        const eva::HighLevelMpccOptions& o = row.options;
        eva::HighLevelMpcc mpcc(*row.field, *row.reference, o);
        eva::HighLevelMpccOptions ceres_options = o;
        ceres_options.minimizer = eva::MpccMinimizer::kCeres;
        eva::HighLevelMpcc ceres(*row.field, *row.reference, ceres_options);
        eva::HighLevelMpccOptions tight_options = o;
        tight_options.function_tolerance = tight_tolerance;
        PaperSolver paper(*row.field, *row.reference, o),
            paper_tight(*row.field, *row.reference, tight_options);
        Times ours, oracle;
        const int steps = eva::test::FlyMpccBenchRow(row, &mpcc, [&](const eva::MpccState& s) {
          const eva::LocalPlanSummary summary = mpcc.Solve(s);
          ours.Add(summary.solve_ms, summary.final_cost, summary.evaluations);
          const eva::LocalPlanSummary c = ceres.Solve(s);
          oracle.Add(c.solve_ms, c.final_cost, c.evaluations);
          paper.Solve(s);
          paper_tight.Solve(s);
        });
        std::printf("%-8.2f %-5s %6zu", row.density_per_m2, o.use_easa ? "on" : "off",
                    ours.ms.size());
        ours.Print();
        oracle.Print();
        paper.times.Print();
        paper_tight.times.Print();
        const double ours_median = ours.Median();
        std::printf(" | %9.2f | %9.2f | %15.2f | %6.2f\n", oracle.Median() / ours_median,
                    paper.times.Median() / ours_median, paper_tight.times.Median() / ours_median,
                    steps * o.dt_s);
      },
      [](double density, const std::string& message) {
        std::printf("%-8.2f no reference: %s\n", density, message.c_str());
      });
  return 0;
}
