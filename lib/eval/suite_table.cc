#include "eva/eval/suite_table.h"

#include <algorithm>
#include <cstdio>

#include "eva/common/statistics.h"

namespace eva {

std::vector<SuiteTableRow> SummarizeRuns(std::vector<RunRecord> records, const Suite* suite) {
  std::sort(records.begin(), records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
  std::vector<SuiteTableRow> rows;
  std::vector<std::vector<const RunRecord*>> groups;
  for (const RunRecord& r : records) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const SuiteTableRow& row) {
      return row.scenario == r.scenario && row.variant == r.variant;
    });
    if (it == rows.end()) {
      rows.push_back({r.scenario, r.variant});
      groups.emplace_back();
      it = rows.end() - 1;
    }
    groups[it - rows.begin()].push_back(&r);
  }
  for (size_t g = 0; g < rows.size(); ++g) {
    SuiteTableRow& row = rows[g];
    std::vector<double> times, solve, bounds, ratios;
    double speed_sum = 0.0;
    row.min_clearance_m = 1e300;
    for (const RunRecord* r : groups[g]) {
      const FlightSummary& s = r->summary;
      ++row.runs;
      if (s.outcome == FlightOutcome::kGoal) {
        ++row.goals;
        times.push_back(s.flight_time_s);
        if (r->lower_bound_s > 0.0) ratios.push_back(s.flight_time_s / r->lower_bound_s);
      }
      if (r->lower_bound_s > 0.0) bounds.push_back(r->lower_bound_s);
      row.collisions += s.outcome == FlightOutcome::kCollision;
      speed_sum += s.mean_speed_mps;
      row.max_speed_mps = std::max(row.max_speed_mps, s.max_speed_mps);
      row.min_clearance_m = std::min(row.min_clearance_m, s.min_clearance_m);
      solve.push_back(s.mpcc_solve_ms_median);
    }
    row.success_rate = static_cast<double>(row.goals) / row.runs;
    row.collision_rate = static_cast<double>(row.collisions) / row.runs;
    const SampleStatistics t = ComputeStatistics(times);
    row.flight_time_mean_s = t.mean;
    row.flight_time_std_s = t.std_dev;
    row.mean_speed_mps = speed_sum / row.runs;
    row.solve_ms_median = ComputeStatistics(solve).mean;
    row.lower_bound_mean_s = ComputeStatistics(bounds).mean;
    row.time_ratio_mean = ComputeStatistics(ratios).mean;
    if (suite != nullptr) {
      for (const SuiteScenario& scenario : suite->scenarios) {
        if (scenario.name != row.scenario) continue;
        const auto it = scenario.paper_flight_time_s.find(row.variant);
        if (it != scenario.paper_flight_time_s.end()) row.paper_flight_time_s = it->second;
      }
    }
  }
  return rows;
}

std::string SuiteTableCsv(const std::vector<SuiteTableRow>& rows) {
  std::string out =
      "scenario,variant,runs,success_rate,collision_rate,flight_time_mean_s,flight_time_std_s,"
      "mean_speed_mps,max_speed_mps,min_clearance_m,mpcc_solve_ms_median,lower_bound_mean_s,"
      "time_ratio_mean,paper_flight_time_s\n";
  char line[512];
  for (const SuiteTableRow& r : rows) {
    std::snprintf(line, sizeof(line),
                  "%s,%s,%d,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.2f\n",
                  r.scenario.c_str(), r.variant.c_str(), r.runs, r.success_rate, r.collision_rate,
                  r.flight_time_mean_s, r.flight_time_std_s, r.mean_speed_mps, r.max_speed_mps,
                  r.min_clearance_m, r.solve_ms_median, r.lower_bound_mean_s, r.time_ratio_mean,
                  r.paper_flight_time_s);
    out += line;
  }
  return out;
}

std::string SuiteTableMarkdown(const std::vector<SuiteTableRow>& rows) {
  std::string out =
      "| scenario | variant | runs | success | collision | flight time (s) | mean speed (m/s) | "
      "max speed (m/s) | min clearance (m) | solve (ms, median) | T / T_lb | paper (s) |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[512];
  for (const SuiteTableRow& r : rows) {
    char time[64] = "-";  // Over the successful flights: none.
    if (r.goals > 0) {
      std::snprintf(time, sizeof(time), "%.2f +- %.2f", r.flight_time_mean_s, r.flight_time_std_s);
    }
    char ratio[32] = "-", paper[32] = "-";
    if (r.time_ratio_mean > 0.0) std::snprintf(ratio, sizeof(ratio), "%.2f", r.time_ratio_mean);
    if (r.paper_flight_time_s > 0.0) {
      std::snprintf(paper, sizeof(paper), "%.2f", r.paper_flight_time_s);
    }
    std::snprintf(
        line, sizeof(line),
        "| %s | %s | %d | %.0f %% | %.0f %% | %s | %.2f | %.2f | %.2f | %.2f | %s | %s |\n",
        r.scenario.c_str(), r.variant.c_str(), r.runs, 100 * r.success_rate, 100 * r.collision_rate,
        time, r.mean_speed_mps, r.max_speed_mps, r.min_clearance_m, r.solve_ms_median, ratio,
        paper);
    out += line;
  }
  return out;
}

}  // namespace eva
