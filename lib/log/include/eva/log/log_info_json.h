// LogInfoJson: what a flight log holds (ReadLogInfo) as the JSON object
// `eva log info --json` prints, and the dict eva.log_info() returns in
// Python (one writer for both, so that they hold the same keys): path,
// format, start_s, end_s, duration_s, topics [{name, type, count, first_s,
// last_s, rate_hz; ULog: multi_id, message_size, total_bytes}], info {key:
// value} (ULog info messages; a bag's truncated, compression, ...), tf
// [{parent, child, count, static, topic}] for bags with TF, and for ULog
// dropouts {count, total_ms, max_ms}, messages, parameters and
// corrupt_messages.
#pragma once

#include <nlohmann/json.hpp>

#include "eva/log/log_info.h"

namespace eva {

nlohmann::json LogInfoJson(const LogInfo& info);

}  // namespace eva
