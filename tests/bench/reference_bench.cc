// A* + Low-level MPC on the paper's 40 x 5 m forests at the four benchmark
// densities (0.04, 0.16, 0.28, 0.40 pillars/m^2; seed 1; 0.1 m grid), from
// (-19, 0, 1) to (19, 0, 1), one thread, one ReferencePlanner reused per map
// as the replanning loop does. Reported per run: total time, and the A* and
// Low-level MPC shares (counters astar_ms, mpc_ms), for the optimal A*
// (heuristic weight 1) and the weighted A* (weight 2), over the whole 38 m
// and as the original planner's local reference (guide cropped at 10 m).
//
//   build/tests/bench/reference_bench
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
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

void BM_Reference(benchmark::State& state, double density, double heuristic_weight,
                  double local_range_m) {
  const Forest& forest = GetForest(density);
  eva::ReferencePlannerOptions options;
  options.astar.heuristic_weight = heuristic_weight;
  options.local_range_m = local_range_m;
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
    benchmark::DoNotOptimize(plan.reference.knots().data());
  }
  state.counters["astar_ms"] = benchmark::Counter(astar_ms, benchmark::Counter::kAvgIterations);
  state.counters["mpc_ms"] = benchmark::Counter(mpc_ms, benchmark::Counter::kAvgIterations);
}

}  // namespace

#define EVA_REFERENCE_BENCH(density, name)                                             \
  BENCHMARK_CAPTURE(BM_Reference, name##_optimal_astar_38m, density, 1.0, 0.0)         \
      ->Unit(benchmark::kMillisecond)                                                  \
      ->Repetitions(5)                                                                 \
      ->ReportAggregatesOnly(true);                                                    \
  BENCHMARK_CAPTURE(BM_Reference, name##_weighted_astar_38m, density, 2.0, 0.0)        \
      ->Unit(benchmark::kMillisecond)                                                  \
      ->Repetitions(5)                                                                 \
      ->ReportAggregatesOnly(true);                                                    \
  BENCHMARK_CAPTURE(BM_Reference, name##_weighted_astar_local_10m, density, 2.0, 10.0) \
      ->Unit(benchmark::kMillisecond)                                                  \
      ->Repetitions(5)                                                                 \
      ->ReportAggregatesOnly(true)

EVA_REFERENCE_BENCH(0.04, d004);
EVA_REFERENCE_BENCH(0.16, d016);
EVA_REFERENCE_BENCH(0.28, d028);
EVA_REFERENCE_BENCH(0.40, d040);

BENCHMARK_MAIN();
