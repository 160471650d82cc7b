// The bad-row policy shared by the log readers: a row is rejected with a
// reason (stop with an eva::Error naming where, or skip and count), accepted
// rows must have increasing time stamps, and a row with the stamp of the
// previous accepted one is dropped and counted (duplicate_stamps).
#pragma once

#include <cstdint>
#include <string>

#include "eva/log/trajectory_io.h"

namespace eva::internal {

class RowValidator {
 public:
  // `unit` names a row in messages: "line" or "message".
  RowValidator(const std::string& path, const std::string& unit, bool skip_bad_rows,
               TrajectoryReadSummary* summary)
      : path_(path), unit_(unit), skip_(skip_bad_rows), summary_(summary) {}

  // Throws eva::Error, or counts the row as skipped.
  void Reject(int64_t row, const std::string& why);
  // False when `stamp` repeats the last accepted one (counted) or, after
  // Reject, comes before it.
  // Stamps are compared as given (nanosecond integers are exact in long
  // double); `seconds` is for the message.
  bool AcceptStamp(int64_t row, long double stamp, double seconds);
  std::string Where(int64_t row) const {
    return path_ + ":" + (unit_ == "line" ? "" : unit_ + " ") + std::to_string(row);
  }

 private:
  std::string path_, unit_;
  bool skip_;
  TrajectoryReadSummary* summary_;
  bool has_last_ = false;
  double last_s_ = 0.0;
  long double last_raw_ = 0.0L;
};

}  // namespace eva::internal
