// What a flight log holds, for `eva log info`: its topics or messages with
// their type, count, rate and time span, and for PX4 ULog files the info
// messages, dropouts and logged strings, as pyulog's ulog_info and
// ulog_messages report them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace eva {

struct LogTopicInfo {
  std::string name;          // Topic, ULog topic, or the file's rows ("rows").
  std::string type;          // Message type (ROS), "" otherwise.
  int multi_id = -1;         // ULog: the instance.
  int64_t message_size = 0;  // ULog: bytes per sample (pyulog's "message size").
  int64_t count = 0;
  double first_s = 0.0, last_s = 0.0;  // Of the log's clock (log time for bags).
  double RateHz() const {
    return count > 1 && last_s > first_s ? static_cast<double>(count - 1) / (last_s - first_s)
                                         : 0.0;
  }
};

// A transform of a bag's TF tree (/tf and /tf_static), for --topic
// "/tf:PARENT.CHILD".
struct LogTfEdge {
  std::string parent, child;
  int64_t count = 0;   // Transforms recorded.
  bool fixed = false;  // From /tf_static.
};

struct LogInfo {
  std::string path, format;
  double start_s = 0.0, end_s = 0.0;  // ULog: from the header's timestamp to the last data.
  std::vector<LogTopicInfo> topics;
  std::vector<std::pair<std::string, std::string>> info;  // ULog info messages; bag metadata.
  // ULog dropouts (durations in milliseconds) and logged strings
  // ("h:mm:ss LEVEL: text", as pyulog's ulog_messages prints them).
  std::vector<int> dropouts_ms;
  std::vector<std::string> messages;
  std::vector<LogTfEdge> tf_edges;  // Bags with TF: one per parent-child pair, sorted.
  int64_t parameters = 0;           // ULog: initial parameters.
  int64_t corrupt_messages = 0;     // ULog: data of a size its format does not allow.
};

// "h:mm:ss" of a time in seconds, as pyulog prints times (truncated to
// whole seconds; negative times with a '-'; any double, NaN as "?").
std::string ClockText(double t_s);

// Reads `path` in `format` (a name of LogFormatNames(), or "auto"). Throws
// eva::Error naming the file.
LogInfo ReadLogInfo(const std::string& path, const std::string& format = "auto");

}  // namespace eva
