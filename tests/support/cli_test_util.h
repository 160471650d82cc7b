// What the tests of sweeps share (eva ablate's and the cluster's): a tiny
// suite and runs.csv without its timings.
#pragma once

#include <sstream>
#include <string>

#include "eva/eval/run_record.h"

namespace eva::test {

// A suite of 2 scenarios x 2 variants x 2 seeds, 8 flights of about half a
// second each (eva ablate's and the cluster's tests).
constexpr char kTinySuite[] = R"(name: tiny
seeds: 2
scenarios:
  - name: small-forest
    generator: {kind: forest, density: 0.3, size: [12, 5, 3]}
    sensing: range
    vehicle: quadrotor
  - name: gap
    generator: {kind: gap, gap_width: 1.2, block_distance: 0.8, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.05, velocity_mps: 0.1}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
)";

// runs.csv without the timing columns (solve times, wall time), which are
// measurements and differ from run to run.
inline std::string DeterministicRuns(const std::string& path) {
  std::ostringstream out;
  for (RunRecord r : ReadRunsCsv(path)) {
    r.summary.mpcc_solve_ms_median = r.summary.mpcc_solve_ms_p99 = r.summary.mpcc_solve_ms_max = 0;
    r.summary.sim_wall_s = 0;
    out << RunCsvRow(r) << "\n";
  }
  return out.str();
}

}  // namespace eva::test
