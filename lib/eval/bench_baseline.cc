#include "eva/eval/bench_baseline.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "eva/sim/trajectory_metrics.h"

namespace eva {
namespace {

std::string Number(double v) {
  char s[64];
  std::snprintf(s, sizeof(s), "%.9g", v);
  return s;
}

}  // namespace

void AddFlightMetrics(const std::vector<RunRecord>& records, BenchMetrics* metrics) {
  for (const RunRecord& r : records) {
    auto& m = metrics->values[r.scenario + "/" + r.variant + "/seed" + std::to_string(r.seed)];
    const FlightSummary& s = r.summary;
    m["outcome"] = FlightOutcomeName(s.outcome);
    m["flight_time_s"] = Number(s.flight_time_s);
    m["path_length_m"] = Number(s.path_length_m);
    m["mean_speed_mps"] = Number(s.mean_speed_mps);
    m["max_speed_mps"] = Number(s.max_speed_mps);
    m["min_clearance_m"] = Number(s.min_clearance_m);
    m["tracking_rms_m"] = Number(s.tracking_rms_m);
    m["replans"] = Number(s.replans);
  }
}

void AddLogMetrics(const std::string& name, const Trajectory& log, BenchMetrics* metrics) {
  auto& m = metrics->values["log/" + name];
  const TrajectoryMetrics t = ComputeTrajectoryMetrics(log);
  m["samples"] = Number(static_cast<double>(log.size()));
  m["duration_s"] = Number(t.duration_s);
  m["path_length_m"] = Number(t.path_length_m);
  m["max_speed_mps"] = Number(t.max_speed_mps);
}

std::string BenchMetricsCsv(const BenchMetrics& metrics) {
  std::string out = "key,metric,value\n";
  for (const auto& [key, values] : metrics.values) {
    for (const auto& [metric, value] : values) out += key + "," + metric + "," + value + "\n";
  }
  return out;
}

BenchMetrics ReadBenchMetricsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the baseline");
  BenchMetrics m;
  std::string line;
  if (!std::getline(in, line) || line != "key,metric,value") {
    throw Error(path + ":1: not an eva baseline (header 'key,metric,value')");
  }
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto a = line.find(','), b = line.rfind(',');
    if (a == std::string::npos || a == b) {
      throw Error(path + ":" + std::to_string(number) + ": expected key,metric,value");
    }
    m.values[line.substr(0, a)][line.substr(a + 1, b - a - 1)] = line.substr(b + 1);
  }
  return m;
}

std::map<std::string, Tolerance> DefaultTolerances() {
  return {{"flight_time_s", {0.5, 0.0}},    {"path_length_m", {0.0, 0.03}},
          {"mean_speed_mps", {0.1, 0.0}},   {"max_speed_mps", {0.1, 0.0}},
          {"min_clearance_m", {0.05, 0.0}}, {"tracking_rms_m", {0.02, 0.0}},
          {"replans", {3.0, 0.0}},          {"samples", {0.0, 0.0}},
          {"duration_s", {1e-6, 0.0}}};
}

std::vector<BenchDifference> CompareWithBaseline(
    const BenchMetrics& current, const BenchMetrics& baseline,
    const std::map<std::string, Tolerance>& tolerances) {
  std::vector<BenchDifference> out;
  for (const auto& [key, values] : baseline.values) {
    const auto run = current.values.find(key);
    for (const auto& [metric, expected] : values) {
      BenchDifference d{key, metric, expected, "", false, ""};
      if (run == current.values.end() || run->second.count(metric) == 0) {
        d.regression = true;
        d.note = "missing from this run";
        out.push_back(d);
        continue;
      }
      d.current = run->second.at(metric);
      double a = 0.0, b = 0.0;
      if (!ParseFiniteNumber(expected, &a) || !ParseFiniteNumber(d.current, &b)) {
        if (expected != d.current) {
          d.regression = true;
          d.note = "changed";
          out.push_back(d);
        }
        continue;
      }
      const auto t = tolerances.find(metric);
      const Tolerance tol = t != tolerances.end() ? t->second : Tolerance{0.0, 1e-6};
      const double allowed = tol.abs + tol.rel * std::abs(a);
      if (std::abs(b - a) > allowed) {
        d.regression = true;
        char note[96];
        std::snprintf(note, sizeof(note), "%+.4g, outside the tolerance %.4g", b - a, allowed);
        d.note = note;
        out.push_back(d);
      } else if (b != a) {
        char note[96];
        std::snprintf(note, sizeof(note), "%+.4g, within the tolerance %.4g", b - a, allowed);
        d.note = note;
        out.push_back(d);
      }
    }
  }
  for (const auto& [key, values] : current.values) {
    if (baseline.values.count(key) == 0)
      out.push_back({key, "", "", "", false, "new (not in the baseline)"});
  }
  return out;
}

}  // namespace eva
