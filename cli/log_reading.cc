#include "log_reading.h"

#include <iostream>

namespace eva::cli {

std::string FormatNames() {
  std::string names;
  for (const std::string& n : LogFormatNames()) names += (names.empty() ? "" : ", ") + n;
  return names;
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
           {"time_unit", s.nanosecond_stamps ? "ns" : "s"},
           {"velocity", t.velocity_source}};
  if (!s.topic.empty()) (*info)["topic"] = s.topic;
  if (!s.frame.empty()) (*info)["frame"] = s.frame;
  if (summary_out != nullptr) *summary_out = s;
  return t;
}

}  // namespace eva::cli
