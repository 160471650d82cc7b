// High-level MPCC solve times in a receding-horizon flight across the paper's
// 40 x 5 m forests (seed 1; reference from eva's A* + Low-level MPC; ideal
// vehicle: every 0.05 s the vehicle reaches the plan's first knot and the
// MPCC is solved again, warm-started), with and without EASA, one thread.
// On every problem of the flight the paper's own formulation (condensed jerk
// inputs, dense eq. (A), NLopt LD_LBFGS; tests/condensed_mpcc_reference.h)
// solves the same problem too, warm-started from its own previous solution.
// A third solver, eva at a tighter tolerance (1e-6, or the first argument),
// solves the same
// problems too, warm-started from its own solutions: the time eva needs for
// a cost at or below NLopt's. Prints, for each, the median, p99 and max solve
// time and the mean final cost, and the ratios of the medians.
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
  double Median() {
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  }
  double P99() {
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() * 99 / 100];
  }
};

}  // namespace

int main(int argc, char** argv) {
  const double tight_tolerance = argc > 1 ? std::atof(argv[1]) : 1e-6;
  if (!(tight_tolerance > 0.0)) {
    std::fprintf(stderr, "usage: mpcc_bench [TIGHT_TOLERANCE > 0]\n");
    return 2;
  }
  std::printf(
      "%-8s %-5s %6s | %-38s | %-38s | %-38s | %s | %s | %s\n", "density", "EASA", "solves",
      "eva: median / p99 / max ms, cost, evals", "eva tight: median / p99 / max, cost, evals",
      "NLopt: median / p99 / max ms, cost, evals", "NLopt/eva", "NLopt/eva tight", "flight s");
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
      eva::HighLevelMpcc tight(field, plan.reference, tight_options);
      eva::test::CondensedMpccReference paper(field, plan.reference, o);
      std::vector<Eigen::Vector4d> paper_jerks(o.horizon, Eigen::Vector4d::Zero());
      eva::MpccState s;
      s.position_m = map.scenario.start_m;
      Times ours, ours_tight, theirs;
      int steps = 0;
      for (; steps < 1200 && (s.position_m - map.scenario.goal_m).norm() > 0.3; ++steps) {
        const eva::HighLevelMpccSummary summary = mpcc.Solve(s);
        ours.ms.push_back(summary.solve_ms);
        ours.cost += summary.final_cost;
        ours.evaluations += summary.evaluations;
        const eva::HighLevelMpccSummary tight_summary = tight.Solve(s);
        ours_tight.ms.push_back(tight_summary.solve_ms);
        ours_tight.cost += tight_summary.final_cost;
        ours_tight.evaluations += tight_summary.evaluations;
        const auto r = paper.Solve(s, &paper_jerks);
        theirs.ms.push_back(r.solve_ms);
        theirs.cost += r.final_cost;
        theirs.evaluations += r.evaluations;
        // Warm start for the next problem: shift by one step.
        paper_jerks.erase(paper_jerks.begin());
        paper_jerks.push_back(paper_jerks.back());
        s = mpcc.StateAtKnot(1);
      }
      const size_t n = ours.ms.size();
      const double ours_median = ours.Median(), tight_median = ours_tight.Median(),
                   theirs_median = theirs.Median();
      std::printf(
          "%-8.2f %-5s %6zu | %6.3f / %6.3f / %6.3f, %8.3f, %5.1f | %6.3f / %6.3f / %6.3f, %8.3f, "
          "%5.1f | %6.3f / %6.3f / %6.3f, %8.3f, %5.1f | %9.2f | %15.2f | %6.2f\n",
          density, use_easa ? "on" : "off", n, ours_median, ours.P99(), ours.ms.back(),
          ours.cost / n, ours.evaluations / n, tight_median, ours_tight.P99(), ours_tight.ms.back(),
          ours_tight.cost / n, ours_tight.evaluations / n, theirs_median, theirs.P99(),
          theirs.ms.back(), theirs.cost / n, theirs.evaluations / n, theirs_median / ours_median,
          theirs_median / tight_median, steps * o.dt_s);
    }
  }
  return 0;
}
