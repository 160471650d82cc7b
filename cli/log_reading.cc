#include "log_reading.h"

#include <iostream>

namespace eva::cli {

Trajectory ReadLogReporting(const std::string& path, const TrajectoryReadOptions& options,
                            nlohmann::json* info, TrajectoryReadSummary* summary_out) {
  TrajectoryReadSummary s;
  Trajectory t = ReadTrajectory(path, options, &s);
  if (s.duplicate_stamps > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.duplicate_stamps
              << " rows repeat the time stamp of the row before; the first of each is kept\n";
  }
  if (s.bad_rows > 0) {
    std::cerr << "eva: warning: " << path << ": " << s.bad_rows
              << " bad rows skipped (first: " << s.bad_row_messages.front() << ")\n";
  }
  *info = {{"path", path},
           {"format", s.format},
           {"samples", t.size()},
           {"duration_s", t.duration_s()},
           {"bad_rows", s.bad_rows},
           {"duplicate_stamps", s.duplicate_stamps},
           {"velocity", t.velocity_source}};
  if (!s.topic.empty()) (*info)["topic"] = s.topic;
  if (summary_out != nullptr) *summary_out = s;
  return t;
}

}  // namespace eva::cli
