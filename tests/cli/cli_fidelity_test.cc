// Fidelity to the authors' released planner: the `original` profile flies
// each scene of datasets/fidelity within 5 % of the released code's flight
// time (paper_flight_time_s in the suite; README.md there gives their
// source), EASA on and off, through `eva ablate`.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"
#include "test_util.h"

namespace eva {
namespace {

TEST(CliFidelityTest, TheOriginalProfileFliesTheScenesAsTheReleasedCode) {
  const std::string dir = test::ScratchDir("cli_fidelity");
  const std::string suite_path = test::SourcePath("datasets/fidelity/suite.yaml");
  const auto r = test::RunEva(dir, "ablate '" + suite_path + "' --jobs 2 --out f");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Suite suite = ReadSuite(suite_path);
  const std::vector<RunRecord> runs = ReadRunsCsv(dir + "/f/runs.csv");
  ASSERT_EQ(runs.size(), 12u);  // 3 scenes x 4 variants x 1 seed.
  int checked = 0;
  std::map<std::string, double> time;  // "scene variant" -> flight time.
  for (const RunRecord& run : runs) {
    ASSERT_EQ(run.summary.outcome, FlightOutcome::kGoal) << run.scenario << " " << run.variant;
    time[run.scenario + " " + run.variant] = run.summary.flight_time_s;
    for (const SuiteScenario& s : suite.scenarios) {
      if (s.name != run.scenario || !s.paper_flight_time_s.count(run.variant)) continue;
      const double released = s.paper_flight_time_s.at(run.variant);
      EXPECT_NEAR(run.summary.flight_time_s, released, 0.05 * released)
          << run.scenario << " " << run.variant;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
  // EASA's effect: in the released code the corridor takes 44 % longer with
  // it and the pillar 14 %; the original profile reproduces it (measured: 44
  // and 18 %), where the default profile slows by 13 and 0.4 % only.
  const auto effect = [&](const std::string& scene, const std::string& variant) {
    return time[scene + " " + variant] / time[scene + " " + variant + "-no-easa"] - 1.0;
  };
  EXPECT_GT(effect("corridor", "original"), 0.35);
  EXPECT_GT(effect("pillar", "original"), 0.08);
  EXPECT_LT(std::abs(effect("free", "original")), 0.01);
}

}  // namespace
}  // namespace eva
