// Reading a flight log for a command: the library's reader, the warnings a
// user needs on stderr (rows dropped for a repeated time stamp, rows
// skipped), and what was read as JSON for the command's result file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eva/log/trajectory_io.h"

namespace eva::cli {

// `info` receives {path, format, samples, duration_s, bad_rows,
// duplicate_stamps, velocity[, topic]}.
Trajectory ReadLogReporting(const std::string& path, const TrajectoryReadOptions& options,
                            nlohmann::json* info, TrajectoryReadSummary* summary = nullptr);

}  // namespace eva::cli
