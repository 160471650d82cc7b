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
  // The time stamp of a text log's row from its field (for AcceptStamp: the
  // raw value, and seconds): seconds, or nanoseconds since the Unix epoch
  // when the file's first stamp is one (a stamp of 9.46e17 to 4.1e18, the
  // years 2000 to 2100 in nanoseconds, which as seconds would be beyond the
  // year 10^10), as ORB-SLAM3 writes its TUM-like trajectories; then the
  // summary's nanosecond_stamps is set. False, with the row rejected, when
  // the field is not a finite number or its unit is not the file's. With
  // unit_s > 0 the file's unit is given (a header's "t [ms]": 1e-3), and
  // the seconds are the field times unit_s.
  bool ParseStamp(int64_t row, const std::string& field, long double* stamp, double* seconds,
                  double unit_s = 0.0);
  std::string Where(int64_t row) const {
    return path_ + ":" + (unit_ == "line" ? "" : unit_ + " ") + std::to_string(row);
  }

 private:
  std::string path_, unit_;
  bool skip_;
  TrajectoryReadSummary* summary_;
  bool has_last_ = false;
  enum class StampUnit { kUnknown, kSeconds, kNanoseconds } stamp_unit_ = StampUnit::kUnknown;
  double last_s_ = 0.0;
  long double last_raw_ = 0.0L;
};

}  // namespace eva::internal
