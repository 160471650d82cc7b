// The readers and writers behind trajectory_io.h, one file per format.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eva/log/trajectory_io.h"
#include "log/row_validator.h"

namespace eva::internal {

// Calls `row(line_number, raw_line, fields)` for every line of a text file
// that has fields (comments and blank lines skipped). Throws eva::Error when
// the file cannot be opened.
void ForEachTextRow(
    const std::string& path,
    const std::function<void(int64_t, const std::string&, const std::vector<std::string>&)>& row);

// Parses fields[first .. first + count) as finite numbers into out; on
// failure rejects the row (naming the field) and returns false.
bool ParseRowNumbers(const std::vector<std::string>& fields, size_t first, size_t count,
                     int64_t line, RowValidator* validator, double* out);

Trajectory ReadEvaCsv(const std::string& path, RowValidator* validator);
Trajectory ReadTum(const std::string& path, RowValidator* validator);
Trajectory ReadEuroc(const std::string& path, RowValidator* validator);
Trajectory ReadBag(const std::string& path, const std::string& topic, RowValidator* validator,
                   TrajectoryReadSummary* summary);

// Writers: the file at `path` (a temporary one: atomicity is the caller's).
void WriteEvaCsv(const std::string& path, const Trajectory& trajectory);
void WriteTum(const std::string& path, const Trajectory& trajectory);
void WriteEuroc(const std::string& path, const Trajectory& trajectory);
void WriteBag(const std::string& path, const Trajectory& trajectory, const std::string& topic);

}  // namespace eva::internal
