#include "eva/app/log_reading.h"

#include <cmath>
#include <cstdio>

namespace eva {
namespace {

std::vector<std::string> ReadWarnings(const std::string& path, const TrajectoryReadSummary& s) {
  std::vector<std::string> w;
  if (s.duplicate_stamps > 0) {
    w.push_back(path + ": " + std::to_string(s.duplicate_stamps) +
                " rows repeat the time stamp of the row before; the first of each is kept");
  }
  if (s.unset_samples > 0) {
    w.push_back(path + ": " + std::to_string(s.unset_samples) + " samples of '" + s.topic +
                "' have no position (PX4's NaN: not set; Motive: not tracked) and are left out");
  }
  if (s.invalid_samples > 0) {
    w.push_back(path + ": " + std::to_string(s.invalid_samples) + " samples of '" + s.topic +
                "' hold a position PX4's estimator marked invalid (xy_valid or z_valid false) "
                "and are left out (--keep-invalid keeps them)");
  }
  if (!s.estimator_resets.empty()) {
    const size_t n = s.estimator_resets.size();
    std::string text = path + ": PX4's estimator reset " + std::to_string(n) +
                       (n == 1 ? " time" : " times") + " in '" + s.topic + "' (";
    for (size_t i = 0; i < n && i < 3; ++i) {
      const EstimatorReset& r = s.estimator_resets[i];
      char part[96];
      const double jump_m = r.delta_m.norm();
      std::snprintf(part, sizeof(part),
                    std::isfinite(jump_m) ? "%s%s at %.3f s by %.3f m"
                                          : "%s%s at %.3f s, its jump not logged",
                    i > 0 ? "; " : "", r.axes.c_str(), r.t_s, jump_m);
      text += part;
    }
    w.push_back(text + (n > 3 ? "; ..." : "") + "): the trajectory jumps there, as logged");
  }
  if (s.nanosecond_stamps) {
    w.push_back(path +
                ": its time stamps are nanoseconds since the Unix epoch (as ORB-SLAM3 writes "
                "TUM files), read as such");
  }
  if (s.bad_rows > 0) {
    w.push_back(path + ": " + std::to_string(s.bad_rows) +
                (s.bad_rows == 1 ? " bad row skipped (" : " bad rows skipped (first: ") +
                s.bad_row_messages.front() + ")");
  }
  return w;
}

}  // namespace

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

LogRead ReadLog(const std::string& path, const TrajectoryReadOptions& options) {
  LogRead r;
  r.trajectory = ReadTrajectory(path, options, &r.summary);
  r.summary.path = path;
  r.warnings = ReadWarnings(path, r.summary);
  return r;
}

nlohmann::json LogRead::Json() const {
  const TrajectoryReadSummary& s = summary;
  nlohmann::json j = {{"path", s.path},
                      {"format", s.format},
                      {"samples", trajectory.size()},
                      {"duration_s", trajectory.duration_s()},
                      {"bad_rows", s.bad_rows},
                      {"duplicate_stamps", s.duplicate_stamps},
                      {"unset_samples", s.unset_samples},
                      {"invalid_samples", s.invalid_samples},
                      {"estimator_resets", EstimatorResetsJson(s.estimator_resets)},
                      {"time_unit", s.nanosecond_stamps ? "ns" : "s"},
                      {"velocity", trajectory.velocity_source}};
  if (!s.topic.empty()) j["topic"] = s.topic;
  if (!s.frame.empty()) j["frame"] = s.frame;
  return j;
}

nlohmann::json LogRead::DetailJson() const {
  nlohmann::json j = Json();
  j["rows"] = summary.rows;
  j["message_type"] = summary.message_type;
  j["bad_row_messages"] = summary.bad_row_messages;
  j["nanosecond_stamps"] = summary.nanosecond_stamps;
  j["velocity_source"] = trajectory.velocity_source;
  j["has_orientation"] = trajectory.has_orientation;
  // Python's metadata has always named every field.
  j["topic"] = summary.topic;
  j["frame"] = summary.frame;
  return j;
}

}  // namespace eva
