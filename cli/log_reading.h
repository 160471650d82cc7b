// Reading a flight log for a command: the library's reader, the warnings a
// user needs on stderr (rows dropped for a repeated time stamp, rows
// skipped), and what was read as JSON for the command's result file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eva/log/trajectory_io.h"

namespace eva::cli {

// "csv, tum, ..." (LogFormatNames()), for help strings.
std::string FormatNames();
// The help of --topic and --frame, for the commands that read logs.
constexpr char kTopicHelp[] =
    "Topic (bags, MCAP: a topic or /tf:PARENT.CHILD; ULog: NAME[:INSTANCE]; Motive: a rigid "
    "body)";
constexpr char kFrameHelp[] =
    "PX4 logs (ULog, px4_msgs topics): enu (default, converted from NED) or ned; Motive "
    "exports: enu (default, converted from Y up) or motive (as exported)";

// The flag that keeps PX4's invalid estimates (TrajectoryReadOptions::
// keep_invalid_estimates), for the commands that read logs.
constexpr char kKeepInvalidHelp[] =
    "PX4 logs: keep the estimates PX4 marked invalid (xy_valid or z_valid false), dropped by "
    "default";

// PX4's estimator resets as JSON: [{t_s, axes, delta_m: [x, y, z] (null: not logged)}].
nlohmann::json EstimatorResetsJson(const std::vector<EstimatorReset>& resets);

// `info` receives {path, format, samples, duration_s, bad_rows,
// duplicate_stamps, unset_samples, invalid_samples, estimator_resets,
// velocity[, topic, frame]}.
Trajectory ReadLogReporting(const std::string& path, const TrajectoryReadOptions& options,
                            nlohmann::json* info, TrajectoryReadSummary* summary = nullptr);

}  // namespace eva::cli
