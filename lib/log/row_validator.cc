#include "log/row_validator.h"

#include "eva/common/error.h"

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

}  // namespace eva::internal
