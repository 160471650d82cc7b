// High-level MPCC solve times in a receding-horizon flight across the paper's
// 40 x 5 m forests (seed 1; reference from eva's A* + Low-level MPC; ideal
// vehicle: every 0.05 s the vehicle reaches the plan's first knot and the
// MPCC is solved again, warm-started), with and without EASA, one thread.
// On every problem of the flight, three solvers, each warm-started from its
// own previous solution:
//   eva    the library's solver at its defaults;
//   NLopt  the paper's own formulation (condensed jerk inputs, dense eq. (A),
//          NLopt LD_LBFGS; tests/condensed_mpcc_reference.h) at the paper's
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
#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_planner.h"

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
  std::printf(
      "%-8s %-5s %6s | %-38s | %-38s | %-38s | %s | %s | %s\n", "density", "EASA", "solves",
      "eva: median / p99 / max ms, cost, evals", "NLopt: median / p99 / max ms, cost, evals",
      "NLopt tight: median / p99 / max, cost, evals", "NLopt/eva", "NLopt tight/eva", "flight s");
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    eva::MapGeneratorOptions g;
    g.density_per_m2 = density;
    const eva::GeneratedMap map = eva::GenerateMap(eva::MapKind::kForest, g, "forest.pcd");
    const eva::Esdf esdf = eva::Esdf::Compute(eva::GeneratedMapGrid(map));
    const eva::ReferencePlan plan =
        eva::PlanReference(esdf, map.scenario.start_m, map.scenario.goal_m, {});
    if (!plan.ok()) {
      std::printf("%-8.2f no reference: %s\n", density, plan.astar.message.c_str());
      continue;
    }
    const eva::EsdfInterpolator field(esdf);
    for (bool use_easa : {true, false}) {
      eva::HighLevelMpccOptions o;
      o.use_easa = use_easa;
      eva::HighLevelMpcc mpcc(field, plan.reference, o);
      eva::HighLevelMpccOptions tight_options = o;
      tight_options.function_tolerance = tight_tolerance;
      PaperSolver paper(field, plan.reference, o),
          paper_tight(field, plan.reference, tight_options);
      eva::MpccState s;
      s.position_m = map.scenario.start_m;
      Times ours;
      int steps = 0;
      for (; steps < 1200 && (s.position_m - map.scenario.goal_m).norm() > 0.3; ++steps) {
        const eva::LocalPlanSummary summary = mpcc.Solve(s);
        ours.Add(summary.solve_ms, summary.final_cost, summary.evaluations);
        paper.Solve(s);
        paper_tight.Solve(s);
        s = mpcc.StateAtKnot(1);
      }
      std::printf("%-8.2f %-5s %6zu", density, use_easa ? "on" : "off", ours.ms.size());
      ours.Print();
      paper.times.Print();
      paper_tight.times.Print();
      const double ours_median = ours.Median();
      std::printf(" | %9.2f | %15.2f | %6.2f\n", paper.times.Median() / ours_median,
                  paper_tight.times.Median() / ours_median, steps * o.dt_s);
    }
  }
  return 0;
}
