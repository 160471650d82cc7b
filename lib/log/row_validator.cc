#include "row_validator.h"

#include <cstdlib>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva::internal {

void RowValidator::Reject(int64_t row, const std::string& why) {
  const std::string message = Where(row) + ": " + why;
  if (!skip_) throw Error(message + " (--skip-bad-rows skips such rows)");
  ++summary_->bad_rows;
  if (summary_->bad_row_messages.size() < 10) summary_->bad_row_messages.push_back(message);
}

bool RowValidator::AcceptStamp(int64_t row, long double stamp, double seconds) {
  if (has_last_ && stamp == last_raw_) {
    // Real logs repeat a stamp now and then (the TUM RGB-D ground truth
    // does): the first row stands, the others are dropped and counted.
    ++summary_->duplicate_stamps;
    return false;
  }
  if (has_last_ && stamp < last_raw_) {
    Reject(row, "decreasing time stamp " + std::to_string(seconds) + " s (the previous row has " +
                    std::to_string(last_s_) + " s)");
    return false;
  }
  has_last_ = true;
  last_s_ = seconds;
  last_raw_ = stamp;
  ++summary_->rows;
  return true;
}

bool RowValidator::ParseStamp(int64_t row, const std::string& field, long double* stamp,
                              double* seconds, double unit_s) {
  double value = 0.0;
  if (!ParseFiniteNumber(field, &value)) {
    Reject(row, "the time stamp '" + field + "' is not a finite number");
    return false;
  }
  if (unit_s > 0.0) {
    // Integers exactly (up to 19 digits), converted as the EuRoC reader
    // converts its nanoseconds.
    *stamp = std::strtold(field.c_str(), nullptr);
    *seconds = static_cast<double>(*stamp) * unit_s;
    return true;
  }
  // 2000-01-01 and 2100-01-01 in nanoseconds since the Unix epoch.
  const bool nanoseconds = value >= 946684800e9 && value < 4102444800e9;
  if (stamp_unit_ == StampUnit::kUnknown) {
    stamp_unit_ = nanoseconds ? StampUnit::kNanoseconds : StampUnit::kSeconds;
    summary_->nanosecond_stamps = nanoseconds;
  }
  if (nanoseconds != (stamp_unit_ == StampUnit::kNanoseconds)) {
    Reject(row, "the time stamp '" + field + "' is " +
                    (nanoseconds ? "in nanoseconds, the file's in seconds"
                                 : "not in nanoseconds since the epoch, as the file's first"));
    return false;
  }
  // Nanoseconds exactly (19 digits fit a long double's 64-bit mantissa), in
  // seconds as the EuRoC reader converts its integer nanoseconds.
  *stamp = nanoseconds ? std::strtold(field.c_str(), nullptr) : value;
  *seconds = nanoseconds ? static_cast<double>(*stamp) * 1e-9 : value;
  return true;
}

}  // namespace eva::internal
