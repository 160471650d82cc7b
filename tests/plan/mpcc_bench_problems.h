// The problems of mpcc_bench, shared by the benchmark and the tests: the
// paper's 40 x 5 m forests at 0.04, 0.16, 0.28 and 0.40 pillars/m^2 (seed 1),
// each with the reference of eva's A* + Low-level MPC, flown with and
// without EASA. Each row is one (density, EASA) pair.
#pragma once

#include <functional>

#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_planner.h"

namespace eva::test {

struct MpccBenchRow {
  double density_per_m2 = 0.0;
  const EsdfInterpolator* field = nullptr;
  const ReferenceTrajectory* reference = nullptr;
  Eigen::Vector3d start_m, goal_m;
  HighLevelMpccOptions options;  // The defaults, with use_easa set.
};

// Calls `row` for each row; `no_reference` (if set) for a forest whose
// reference failed, with A*'s message.
inline void ForEachMpccBenchRow(
    const std::function<void(const MpccBenchRow&)>& row,
    const std::function<void(double, const std::string&)>& no_reference = nullptr) {
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    MapGeneratorOptions g;
    g.density_per_m2 = density;
    const GeneratedMap map = GenerateMap(MapKind::kForest, g, "forest.pcd");
    const Esdf esdf = Esdf::Compute(GeneratedMapGrid(map));
    const ReferencePlan plan = PlanReference(esdf, map.scenario.start_m, map.scenario.goal_m, {});
    if (!plan.ok()) {
      if (no_reference) no_reference(density, plan.astar.message);
      continue;
    }
    const EsdfInterpolator field(esdf);
    for (bool use_easa : {true, false}) {
      MpccBenchRow r;
      r.density_per_m2 = density;
      r.field = &field;
      r.reference = &plan.reference;
      r.start_m = map.scenario.start_m;
      r.goal_m = map.scenario.goal_m;
      r.options.use_easa = use_easa;
      row(r);
    }
  }
}

// The receding-horizon flight of a row: from the start, every dt the
// vehicle reaches the plan's first knot of `mpcc` and `step(state)` is called
// with the state before the solve; ends at the goal (0.3 m) or after 1200
// steps. Returns the steps flown.
inline int FlyMpccBenchRow(const MpccBenchRow& row, HighLevelMpcc* mpcc,
                           const std::function<void(const MpccState&)>& step) {
  MpccState s;
  s.position_m = row.start_m;
  int steps = 0;
  for (; steps < 1200 && (s.position_m - row.goal_m).norm() > 0.3; ++steps) {
    step(s);
    s = mpcc->StateAtKnot(1);
  }
  return steps;
}

}  // namespace eva::test
