#include "eva/app/compare.h"

#include <cstdio>

#include "eva/common/atomic_file.h"
#include "eva/common/error.h"

namespace eva {
namespace {

nlohmann::json StatsJson(const SampleStatistics& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std_dev},
          {"min", s.min},   {"max", s.max},   {"count", s.count}};
}

}  // namespace

CompareReport Compare(LogRead ref, LogRead est, const CompareOptions& options) {
  std::string error;
  if (!options.association.IsValid(&error)) throw Error(error);
  CompareReport r;
  r.comparison = CompareTrajectories(ref.trajectory, est.trajectory, options);
  r.ref = std::move(ref);
  r.est = std::move(est);
  r.options = options;
  return r;
}

nlohmann::json CompareReport::Json() const {
  const TrajectoryComparison& c = comparison;
  nlohmann::json j;
  if (!ref.summary.path.empty()) j["ref"] = ref.Json();
  if (!est.summary.path.empty()) j["est"] = est.Json();
  j["association"] = {{"mode", options.association.interpolate ? "interpolate" : "nearest"},
                      {"matched", c.association.matched()},
                      {"candidates", c.association.candidates},
                      {"max_dt_s", options.association.max_dt_s},
                      {"largest_dt_s", c.association.max_abs_dt_s},
                      {"offset_s", options.association.est_time_offset_s}};
  const Eigen::Matrix3d& m = c.alignment.rotation;
  j["alignment"] = {
      {"mode", AlignmentModeName(options.alignment)},
      {"rotation",
       {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}}},
      {"translation",
       {c.alignment.translation.x(), c.alignment.translation.y(), c.alignment.translation.z()}}};
  j["position_error_m"] = StatsJson(c.position);
  j["axis_rmse_m"] = {c.axis_rmse_m.x(), c.axis_rmse_m.y(), c.axis_rmse_m.z()};
  if (c.speed.count > 0) j["speed_error_mps"] = StatsJson(c.speed);
  return j;
}

std::string CompareReport::ErrorsCsv() const {
  const TrajectoryComparison& c = comparison;
  std::string csv = "t,t_from_start,error_m,ex,ey,ez,speed_error_mps,ref_x,ref_y,ref_z,x,y,z\n";
  char row[320];
  for (int k = 0; k < c.association.matched(); ++k) {
    const Eigen::Vector3d& e = c.error_m[k];
    const Eigen::Vector3d& p = c.association.ref_position_m[k];
    const Eigen::Vector3d q = p + e;
    std::snprintf(row, sizeof(row),
                  "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                  c.association.t_s[k], c.association.t_s[k] - c.association.t_s[0],
                  c.position_error_m[k], e.x(), e.y(), e.z(),
                  c.speed_error_mps.empty() ? "" : std::to_string(c.speed_error_mps[k]).c_str(),
                  p.x(), p.y(), p.z(), q.x(), q.y(), q.z());
    csv += row;
  }
  return csv;
}

std::string CompareReport::Table() const {
  const TrajectoryComparison& c = comparison;
  std::string text;
  char line[256];
  const auto stats = [&](const char* name, const SampleStatistics& s, const char* unit) {
    std::snprintf(line, sizeof(line), "%-22s %9.4f %9.4f %9.4f %9.4f %9.4f %9.4f  %s\n", name,
                  s.rmse, s.mean, s.median, s.std_dev, s.min, s.max, unit);
    text += line;
  };
  std::snprintf(line, sizeof(line), "%-22s %9s %9s %9s %9s %9s %9s\n", "", "rmse", "mean", "median",
                "std", "min", "max");
  text += line;
  stats("position error (APE)", c.position, "m");
  if (c.speed.count > 0) stats("speed error", c.speed, "m/s");
  std::snprintf(line, sizeof(line),
                "per-axis RMSE          x %.4f  y %.4f  z %.4f m; %d pairs, align %s\n",
                c.axis_rmse_m.x(), c.axis_rmse_m.y(), c.axis_rmse_m.z(), c.association.matched(),
                AlignmentModeName(options.alignment).c_str());
  return text + line;
}

std::vector<std::string> CompareFileNames() {
  return {"compare.json", "errors.csv", "estimate_aligned.tum"};
}

void WriteCompareDirectory(const std::string& dir, const CompareReport& report, bool overwrite) {
  CreateOutputDirectory(dir);
  const std::string d = dir + "/";
  WriteFileAtomically(d + "errors.csv", overwrite, report.ErrorsCsv());
  WriteTrajectory(d + "estimate_aligned.tum", report.comparison.aligned_estimate, "tum", overwrite);
  WriteFileAtomically(d + "compare.json", overwrite, report.Json().dump(2) + "\n");
}

}  // namespace eva
