// High-level MPCC solve times in a receding-horizon flight across the paper's
// 40 x 5 m forests (seed 1; reference from eva's A* + Low-level MPC; ideal
// vehicle: every 0.05 s the vehicle reaches the plan's first knot and the
// MPCC is solved again, warm-started), with and without EASA, one thread.
// Prints the median, p99 and max solve time and the mean final cost per run.
//
//   build/tests/bench/mpcc_bench
//
// Not yet here (see the issue): the reference solver of the paper's own
// formulation (condensed jerk inputs with NLopt's LD_LBFGS) for the ratio.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_planner.h"

int main() {
  std::printf("%-8s %-8s %7s %9s %9s %9s %8s %11s %9s\n", "density", "EASA", "solves",
              "median ms", "p99 ms", "max ms", "mean it", "mean cost", "flight s");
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
      eva::MpccState s;
      s.position_m = map.scenario.start_m;
      std::vector<double> ms;
      double cost = 0.0, iterations = 0.0;
      int steps = 0;
      for (; steps < 1200 && (s.position_m - map.scenario.goal_m).norm() > 0.3; ++steps) {
        const eva::HighLevelMpccSummary summary = mpcc.Solve(s);
        ms.push_back(summary.solve_ms);
        cost += summary.final_cost;
        iterations += summary.iterations;
        s = mpcc.StateAtKnot(1);
      }
      std::sort(ms.begin(), ms.end());
      std::printf("%-8.2f %-8s %7zu %9.3f %9.3f %9.3f %8.1f %11.3f %9.2f\n", density,
                  use_easa ? "on" : "off", ms.size(), ms[ms.size() / 2], ms[ms.size() * 99 / 100],
                  ms.back(), iterations / ms.size(), cost / ms.size(), steps * o.dt_s);
    }
  }
  return 0;
}
