#include "log_reading.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace eva::cli {

std::string FormatNames() {
  std::string names;
  for (const std::string& n : LogFormatNames()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

nlohmann::json EstimatorResetsJson(const std::vector<EstimatorReset>& resets) {
  nlohmann::json out = nlohmann::json::array();
  for (const EstimatorReset& r : resets) {
    nlohmann::json delta = nlohmann::json::array();
    for (int k = 0; k < 3; ++k) {
      if (std::isfinite(r.delta_m[k])) {
        delta.push_back(r.delta_m[k]);
      } else {
        delta.push_back(nullptr);
      }
    }
    out.push_back({{"t_s", r.t_s}, {"axes", r.axes}, {"delta_m", delta}});
  }
  return out;
}

Trajectory ReadLogReporting(const std::string& path, const TrajectoryReadOptions& options,
                            nlohmann::json* info, TrajectoryReadSummary* summary_out) {
  TrajectoryReadSummary s;
  Trajectory t = ReadTrajectory(path, options, &s);
  if (s.duplicate_stamps > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.duplicate_stamps
              << " rows repeat the time stamp of the row before; the first of each is kept\n";
  }
  if (s.unset_samples > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.unset_samples << " samples of '" << s.topic
              << "' have no position (PX4's NaN: not set; Motive: not tracked) and are left out\n";
  }
  if (s.invalid_samples > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.invalid_samples << " samples of '" << s.topic
              << "' hold a position PX4's estimator marked invalid (xy_valid or z_valid false) "
                 "and are left out (--keep-invalid keeps them)\n";
  }
  if (!s.estimator_resets.empty()) {
    std::cerr << "eva: warning: " << path << ": PX4's estimator reset " << s.estimator_resets.size()
              << (s.estimator_resets.size() == 1 ? " time" : " times") << " in '" << s.topic
              << "' (";
    for (size_t i = 0; i < s.estimator_resets.size() && i < 3; ++i) {
      const EstimatorReset& r = s.estimator_resets[i];
      char text[96];
      const double jump_m = r.delta_m.norm();
      std::snprintf(text, sizeof(text),
                    std::isfinite(jump_m) ? "%s%s at %.3f s by %.3f m"
                                          : "%s%s at %.3f s, its jump not logged",
                    i > 0 ? "; " : "", r.axes.c_str(), r.t_s, jump_m);
      std::cerr << text;
    }
    std::cerr << (s.estimator_resets.size() > 3 ? "; ..." : "")
              << "): the trajectory jumps there, as logged\n";
  }
  if (s.nanosecond_stamps) {
    std::cerr << "eva: warning: " << path
              << ": its time stamps are nanoseconds since the Unix epoch (as ORB-SLAM3 writes "
                 "TUM files), read as such\n";
  }
  if (s.bad_rows > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.bad_rows
              << (s.bad_rows == 1 ? " bad row skipped (" : " bad rows skipped (first: ")
              << s.bad_row_messages.front() << ")\n";
  }
  *info = {{"path", path},
           {"format", s.format},
           {"samples", t.size()},
           {"duration_s", t.duration_s()},
           {"bad_rows", s.bad_rows},
           {"duplicate_stamps", s.duplicate_stamps},
           {"unset_samples", s.unset_samples},
           {"invalid_samples", s.invalid_samples},
           {"estimator_resets", EstimatorResetsJson(s.estimator_resets)},
           {"time_unit", s.nanosecond_stamps ? "ns" : "s"},
           {"velocity", t.velocity_source}};
  if (!s.topic.empty()) (*info)["topic"] = s.topic;
  if (!s.frame.empty()) (*info)["frame"] = s.frame;
  if (summary_out != nullptr) *summary_out = s;
  return t;
}

}  // namespace eva::cli
