// The paper's benchmark (datasets/paper/benchmark.yaml) through the real
// binary, two seeds per scenario: SDDM flies every map, slower than EVA on
// every forest (the paper's Table II ordering), the gap growing from the
// sparsest to the densest forest; every flight is at or above its lower
// bound; the table carries the paper's numbers.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "eva/common/text_fields.h"
#include "test_util.h"

namespace eva {
namespace {

TEST(CliPaperBenchmark, SddmIsSlowerThanEvaAndTheGapGrowsWithDensity) {
  const std::string dir = test::ScratchDir("cli_paper_benchmark");
  const auto r = test::RunEva(dir, "ablate '" + test::SourcePath("datasets/paper/benchmark.yaml") +
                                       "' --seeds 2 --jobs 2 --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| forest-0.16 | sddm | 2 |"), std::string::npos) << r.out;
  std::istringstream table(test::Slurp(dir + "/out/table.csv"));
  std::string line;
  std::getline(table, line);
  const std::vector<std::string> header = SplitFields(line);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::map<std::string, std::map<std::string, std::vector<std::string>>> rows;
  while (std::getline(table, line)) {
    const std::vector<std::string> f = SplitFields(line);
    rows[f[0]][f[1]] = f;
  }
  ASSERT_EQ(rows.size(), 5u);
  const auto number = [&](const std::string& scenario, const std::string& variant,
                          const std::string& name) {
    return std::stod(rows.at(scenario).at(variant).at(column(name)));
  };
  for (const auto& [scenario, variants] : rows) {
    for (const std::string variant : {"eva", "no-easa", "sddm"}) {
      EXPECT_EQ(number(scenario, variant, "success_rate"), 1.0) << scenario << " " << variant;
      EXPECT_GE(number(scenario, variant, "time_ratio_mean"), 1.0) << scenario << " " << variant;
    }
    EXPECT_GT(number(scenario, "eva", "paper_flight_time_s"), 19.0) << scenario;
  }
  double previous_gap = 0.0;
  for (const std::string scenario : {"forest-0.04", "forest-0.40"}) {
    const double gap = number(scenario, "sddm", "flight_time_mean_s") -
                       number(scenario, "eva", "flight_time_mean_s");
    EXPECT_GT(gap, previous_gap) << scenario;
    previous_gap = gap;
  }
  for (const std::string scenario : {"forest-0.16", "forest-0.28"}) {
    EXPECT_GT(number(scenario, "sddm", "flight_time_mean_s"),
              number(scenario, "eva", "flight_time_mean_s"))
        << scenario;
  }
}

}  // namespace
}  // namespace eva
