// The table of flight-log formats behind trajectory_io.h, internal to the
// log layer: one entry per format with its name, extensions, magic bytes,
// reader, writer (if any) and whether it has topics. The table drives
// detection (by extension, then by the first bytes), --format, the CLI's
// help, the error messages and the fuzz targets: a new format is its own
// file and one entry in log_format_table.cc.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "row_validator.h"

namespace eva::internal {

using LogReader = Trajectory (*)(const std::string& path, const TrajectoryReadOptions& options,
                                 RowValidator* validator, TrajectoryReadSummary* summary);
// Writes the file at `path` (a temporary one: atomicity is the caller's).
using LogWriter = void (*)(const std::string& path, const Trajectory& trajectory,
                           const std::string& topic);
using LogInfoReader = LogInfo (*)(const std::string& path);

struct LogFormat {
  const char* name;
  const char* description;
  std::vector<std::string> extensions;  // Lower case, with the dot.
  std::string magic;                    // The file's first bytes; empty: none.
  bool directory;                       // Also read from a folder (ROS 2 bags).
  bool has_topics;
  LogReader read;
  LogWriter write;     // Null: not written.
  LogInfoReader info;  // Null: the rows of the trajectory read.
  // When formats share an extension: whether the file is this one (null:
  // yes, the fallback).
  bool (*claims)(const std::string& path);
};

const std::vector<LogFormat>& LogFormatTable();
// Throws eva::Error "unknown log format 'x' (csv, tum, ...)".
const LogFormat& FindLogFormat(const std::string& name);
// By extension (a folder: a ROS 2 bag), else by the first bytes; throws
// eva::Error naming the file and the formats otherwise.
const LogFormat& DetectLogFormat(const std::string& path);

// Calls `line_fn(line_number, line)` for every line of a text file, plain
// or gzip-compressed (by its data: "groundtruth.txt.gz"), without its '\n',
// until it returns false. Throws eva::Error when the file cannot be opened
// or read, or its gzip data are cut short or corrupt.
void ForEachTextLine(const std::string& path,
                     const std::function<bool(int64_t, std::string*)>& line_fn);

// Calls `row(line_number, fields)` for every line of a text file
// (ForEachTextLine's) that has fields (SplitFields'; comments and blank
// lines skipped), a UTF-8 byte order mark at its start removed (spreadsheets
// write one).
void ForEachTextRow(const std::string& path,
                    const std::function<void(int64_t, const std::vector<std::string>&)>& row);

// Removes a UTF-8 byte order mark from the start of `first_line`.
void StripByteOrderMark(std::string* first_line);

// Whether the text file's first line (its byte order mark removed) starts
// with `prefix`; false for a file that cannot be read (a format's claim).
bool FirstLineStartsWith(const std::string& path, const std::string& prefix);

// Parses fields[first .. first + count) as finite numbers into out; on
// failure rejects the row (naming the field) and returns false.
bool ParseRowNumbers(const std::vector<std::string>& fields, size_t first, size_t count,
                     int64_t line, RowValidator* validator, double* out);

// The readers and writers, one file per format.
Trajectory ReadEvaCsv(const std::string& path, RowValidator* validator);
Trajectory ReadTum(const std::string& path, RowValidator* validator);
Trajectory ReadEuroc(const std::string& path, RowValidator* validator);
bool IsEurocCsv(const std::string& path);
Trajectory ReadBag(const std::string& path, const TrajectoryReadOptions& options,
                   RowValidator* validator, TrajectoryReadSummary* summary);
LogInfo BagInfo(const std::string& path);
Trajectory ReadUlogTrajectory(const std::string& path, const TrajectoryReadOptions& options,
                              RowValidator* validator, TrajectoryReadSummary* summary);
LogInfo UlogInfo(const std::string& path);
LogInfo Ros2BagInfo(const std::string& path);
Trajectory ReadMotive(const std::string& path, const TrajectoryReadOptions& options,
                      RowValidator* validator, TrajectoryReadSummary* summary);
LogInfo MotiveInfo(const std::string& path);
bool IsMotiveCsv(const std::string& path);
Trajectory ReadRostopicCsv(const std::string& path, RowValidator* validator);
bool IsRostopicCsv(const std::string& path);

void WriteEvaCsv(const std::string& path, const Trajectory& trajectory);
void WriteTum(const std::string& path, const Trajectory& trajectory);
void WriteEuroc(const std::string& path, const Trajectory& trajectory);
void WriteBag(const std::string& path, const Trajectory& trajectory, const std::string& topic);
void WriteMcap(const std::string& path, const Trajectory& trajectory, const std::string& topic,
               const std::vector<TimedPath>& paths);

}  // namespace eva::internal
