// A* + Low-level MPC on the paper's 40 x 5 m forests at the four benchmark
// densities (0.04, 0.16, 0.28, 0.40 pillars/m^2; seed 1; 0.1 m grid), from
// (-19, 0, 1) to (19, 0, 1), one thread, one ReferencePlanner reused per map
// as the replanning loop does. Reported per run: total time, and the A* and
// Low-level MPC shares (counters astar_ms, mpc_ms), for the optimal A*
// (heuristic weight 1) and the weighted A* (weight 2), over the whole 38 m
// and as the original planner's local reference (guide cropped at 10 m).
// The weighted A*'s references are solved by both Low-level MPC solvers in
// the same run, Ceres' (mpc_solver ceres) and eva's (the default, Ceres'
// arithmetic): after the runs the program prints, per density, both mean
// times and costs (equal) and their ratio.
//
//   build/tests/bench/reference_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
#include "eva/plan/low_level_mpc.h"
#include "eva/plan/reference_planner.h"

namespace {

struct Forest {
  eva::Scenario scenario;
  eva::Esdf esdf;
};

const Forest& GetForest(double density) {
  static std::map<double, std::unique_ptr<Forest>> forests;
  auto& slot = forests[density];
  if (slot) return *slot;
  eva::MapGeneratorOptions o;
  o.density_per_m2 = density;
  const eva::GeneratedMap map = eva::GenerateMap(eva::MapKind::kForest, o, "forest.pcd");
  slot = std::make_unique<Forest>(
      Forest{map.scenario, eva::Esdf::Compute(eva::GeneratedMapGrid(map))});
  return *slot;
}

// Per density, range and solver: the Low-level MPC's summed time (ms) and
// final cost, and the solves.
struct MpcTotals {
  double ms = 0.0, cost = 0.0;
  int solves = 0;
};
std::map<std::string, MpcTotals>& Totals() {
  static std::map<std::string, MpcTotals> totals;
  return totals;
}

void BM_Reference(benchmark::State& state, double density, double heuristic_weight,
                  double local_range_m, eva::LowLevelMpcSolver solver) {
  const Forest& forest = GetForest(density);
  eva::ReferencePlannerOptions options;
  options.astar.heuristic_weight = heuristic_weight;
  options.local_range_m = local_range_m;
  options.mpc.solver = solver;
  MpcTotals& totals = Totals()[std::to_string(density).substr(0, 4) + " " +
                               (local_range_m > 0.0 ? "local 10 m" : "38 m") + " " +
                               eva::LowLevelMpcSolverName(solver)];
  eva::ReferencePlanner planner(forest.esdf, options);
  double astar_ms = 0.0, mpc_ms = 0.0;
  for (auto _ : state) {
    const eva::ReferencePlan plan = planner.Plan(forest.scenario.start_m, forest.scenario.goal_m);
    if (!plan.ok()) {
      state.SkipWithError(plan.astar.message.c_str());
      break;
    }
    astar_ms += plan.astar.time_ms;
    mpc_ms += plan.mpc.solve_ms;
    if (heuristic_weight != 1.0) {
      totals.ms += plan.mpc.solve_ms;
      totals.cost += plan.mpc.final_cost;
      ++totals.solves;
    }
    benchmark::DoNotOptimize(plan.reference.knots().data());
  }
  state.counters["astar_ms"] = benchmark::Counter(astar_ms, benchmark::Counter::kAvgIterations);
  state.counters["mpc_ms"] = benchmark::Counter(mpc_ms, benchmark::Counter::kAvgIterations);
}

}  // namespace

#define EVA_REFERENCE_BENCH_ROW(density, name, weight, range, solver)   \
  BENCHMARK_CAPTURE(BM_Reference, name, density, weight, range, solver) \
      ->Unit(benchmark::kMillisecond)                                   \
      ->Repetitions(5)                                                  \
      ->ReportAggregatesOnly(true)
#define EVA_REFERENCE_BENCH(density, name)                                             \
  EVA_REFERENCE_BENCH_ROW(density, name##_optimal_astar_38m, 1.0, 0.0,                 \
                          eva::LowLevelMpcSolver::kCeres);                             \
  EVA_REFERENCE_BENCH_ROW(density, name##_weighted_astar_38m, 2.0, 0.0,                \
                          eva::LowLevelMpcSolver::kCeres);                             \
  EVA_REFERENCE_BENCH_ROW(density, name##_weighted_astar_38m_eva_mpc, 2.0, 0.0,        \
                          eva::LowLevelMpcSolver::kEva);                               \
  EVA_REFERENCE_BENCH_ROW(density, name##_weighted_astar_local_10m, 2.0, 10.0,         \
                          eva::LowLevelMpcSolver::kCeres);                             \
  EVA_REFERENCE_BENCH_ROW(density, name##_weighted_astar_local_10m_eva_mpc, 2.0, 10.0, \
                          eva::LowLevelMpcSolver::kEva)

EVA_REFERENCE_BENCH(0.04, d004);
EVA_REFERENCE_BENCH(0.16, d016);
EVA_REFERENCE_BENCH(0.28, d028);
EVA_REFERENCE_BENCH(0.40, d040);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  for (const auto& [key, eva_totals] : Totals()) {
    if (key.size() < 4 || key.substr(key.size() - 4) != " eva") continue;
    const std::string row = key.substr(0, key.size() - 4);
    const auto ceres = Totals().find(row + " ceres");
    if (ceres == Totals().end() || eva_totals.solves == 0 || ceres->second.solves == 0) continue;
    const MpcTotals& c = ceres->second;
    const double eva_ms = eva_totals.ms / eva_totals.solves, ceres_ms = c.ms / c.solves;
    std::printf(
        "density %s, %-10s Low-level MPC: eva %6.3f ms (cost %.6g), Ceres %6.3f ms (cost %.6g): "
        "eva is %.1fx faster\n",
        row.substr(0, 4).c_str(), row.substr(5).c_str(), eva_ms,
        eva_totals.cost / eva_totals.solves, ceres_ms, c.cost / c.solves, ceres_ms / eva_ms);
  }
  benchmark::Shutdown();
  return 0;
}
