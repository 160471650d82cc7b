// Exactness of flights through a window (flight.h, map_window.h): when the
// window holds all the planner reads, a flight is the dense-grid flight bit
// for bit. Flown as the paper benchmark is (datasets/paper/benchmark.yaml:
// its 20 seeds of forests at every density, the gate), plus a gap flight,
// each once on the dense grid and once forced through a window that covers
// the map (max_dense_voxels 0).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <mutex>
#include <tuple>

#include "eva/eval/suite.h"
#include "eva/eval/suite_runner.h"
#include "test_util.h"

namespace eva {
namespace {

constexpr char kSuite[] = R"(name: window-exactness
seeds: 20
scenarios:
  - {name: forest-0.04, generator: {kind: forest, density: 0.04}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.16, generator: {kind: forest, density: 0.16}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.28, generator: {kind: forest, density: 0.28}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.40, generator: {kind: forest, density: 0.40}, sensing: range, vehicle: quadrotor}
  - name: gate
    generator: {kind: gate, gate_width: 1.0, gate_height: 2.0, gate_offset: 1.5}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.02, velocity_mps: 0.05}
  - name: gap
    generator: {kind: gap, gap_width: 1.0, block_distance: 1.0, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.03, velocity_mps: 0.05}
variants:
  - {name: dense}
  - {name: window, config: {flight: {max_dense_voxels: 0, window_m: 48, window_height_m: 8}}}
)";

TEST(WindowExactnessTest, AWindowHoldingTheMapFliesTheDenseFlightBitForBit) {
  const std::string dir = test::ScratchDir("window_exactness");
  std::ofstream(dir + "/suite.yaml") << kSuite;
  const Suite suite = ReadSuite(dir + "/suite.yaml");
  std::map<std::tuple<std::string, uint32_t, std::string>, FlightLog> logs;
  std::mutex mutex;
  SuiteRunnerOptions options;
  options.jobs = 2;
  options.on_done = [&](const RunRecord& r, const FlightLog& log) {
    std::lock_guard<std::mutex> lock(mutex);
    logs[{r.scenario, r.seed, r.variant}] = log;
  };
  const std::vector<RunRecord> records =
      RunSuite(suite, SuiteRuns(suite, suite.seeds, {}), options);
  ASSERT_EQ(records.size(), 6u * 2u * 20u);
  int goals = 0;
  for (const RunRecord& r : records) {
    if (r.variant != "dense") continue;
    const FlightLog& dense = logs.at({r.scenario, r.seed, "dense"});
    const FlightLog& window = logs.at({r.scenario, r.seed, "window"});
    const std::string name = r.scenario + " seed " + std::to_string(r.seed);
    EXPECT_EQ(dense.summary.window_shifts, 0) << name;
    ASSERT_EQ(dense.flown.size(), window.flown.size()) << name;
    for (size_t i = 0; i < dense.flown.size(); ++i) {
      ASSERT_EQ(dense.flown.samples[i].position_m, window.flown.samples[i].position_m)
          << name << " sample " << i;
      ASSERT_EQ(dense.flown.samples[i].velocity_mps, window.flown.samples[i].velocity_mps)
          << name << " sample " << i;
      ASSERT_EQ(dense.clearance_m[i], window.clearance_m[i]) << name << " sample " << i;
    }
    EXPECT_EQ(dense.summary.outcome, window.summary.outcome) << name;
    EXPECT_EQ(dense.summary.min_clearance_m, window.summary.min_clearance_m) << name;
    EXPECT_EQ(dense.summary.replans, window.summary.replans) << name;
    goals += dense.summary.outcome == FlightOutcome::kGoal;
  }
  EXPECT_GT(goals, 100);  // Flights that go somewhere, not 120 failures alike.
}

}  // namespace
}  // namespace eva
