// eva bench on the shipped regression suite: passes against its baseline,
// and a perturbed baseline is caught as a regression (exit 1).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "test_util.h"

namespace eva {
namespace {

TEST(CliBenchTest, TheShippedSuiteMatchesItsBaseline) {
  const std::string dir = test::ScratchDir("cli_bench_ok");
  const auto r =
      test::RunEva(dir, "bench '" + test::SourcePath("datasets/regression") + "' --jobs 2");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" 0 regression(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("16 flights, 3 logs"), std::string::npos) << r.err;
}

TEST(CliBenchTest, APerturbedMetricIsARegression) {
  const std::string dir = test::ScratchDir("cli_bench_perturbed");
  std::string baseline = test::Slurp(test::SourcePath("datasets/regression/baseline.csv"));
  const std::string suite = test::SourcePath("datasets/regression/bench.yaml");
  // Flight time 2 s off: outside the 0.5 s tolerance.
  const std::regex time_row("(gate/eva/seed1,flight_time_s,)([0-9.]+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(baseline, m, time_row));
  const double t = std::stod(m[2]);
  const auto with_time = [&](double v) {
    return m.prefix().str() + m[1].str() + std::to_string(v) + m.suffix().str();
  };
  std::ofstream(dir + "/time.csv") << with_time(t + 2.0);
  auto r = test::RunEva(dir, "bench '" + suite + "' --baseline time.csv");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("REGRESSION gate/eva/seed1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("flight_time_s"), std::string::npos);
  EXPECT_NE(r.out.find(" 1 regression(s)"), std::string::npos) << r.out;
  // 0.2 s off is within the tolerance: reported, not failed.
  std::ofstream(dir + "/small.csv") << with_time(t + 0.2);
  r = test::RunEva(dir, "bench '" + suite + "' --baseline small.csv");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("within the tolerance"), std::string::npos) << r.out;
  // ...unless the tolerance is tightened.
  r = test::RunEva(dir, "bench '" + suite + "' --baseline small.csv --tolerance flight_time_s=0.1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  // A changed outcome, and a log whose sample count changed.
  std::string outcome =
      std::regex_replace(baseline, std::regex("gap-1.2-block-0.8/no-easa/seed1,outcome,collision"),
                         "gap-1.2-block-0.8/no-easa/seed1,outcome,goal");
  outcome = std::regex_replace(outcome, std::regex("log/euroc-V102,samples,16702"),
                               "log/euroc-V102,samples,16701");
  ASSERT_NE(outcome, baseline);
  std::ofstream(dir + "/outcome.csv") << outcome;
  r = test::RunEva(dir, "bench '" + suite + "' --baseline outcome.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(" 2 regression(s)"), std::string::npos) << r.out;
  // Bad input.
  EXPECT_EQ(test::RunEva(dir, "bench '" + suite + "' --baseline nothere.csv").exit_code, 2);
  EXPECT_EQ(test::RunEva(dir, "bench '" + suite + "' --tolerance speed").exit_code, 2);
}

}  // namespace
}  // namespace eva
