// Reading a flight log for a command: the library's reader (ReadLog) with
// its warnings printed on stderr, and the help strings of the options that
// choose what is read.
#pragma once

#include <string>

#include "eva/app/log_reading.h"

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

// ReadLog, its warnings printed on stderr ("eva: warning: ...").
LogRead ReadLogPrinting(const std::string& path, const TrajectoryReadOptions& options);

// Each line of `text` on stderr after `prefix` ("eva: ").
void PrintLines(const std::string& prefix, const std::string& text);

}  // namespace eva::cli
