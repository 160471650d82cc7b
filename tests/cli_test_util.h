// Running the real `eva` binary from a test.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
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

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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

// Runs the shell command `command` in `dir`, capturing its output.
inline CommandResult RunCommand(const std::string& dir, const std::string& command) {
  const std::string out = dir + "/.stdout", err = dir + "/.stderr";
  const std::string line = "cd '" + dir + "' && " + command + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(line.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

// Runs `eva ARGS` in `dir` (shell syntax allowed in args).
inline CommandResult RunEva(const std::string& dir, const std::string& args) {
  return RunCommand(dir, "'" + std::string(EVA_BINARY) + "' " + args);
}

}  // namespace eva::test
