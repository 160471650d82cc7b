// PX4 ULog files (.ulg), internal to the log layer: a reader of the
// published format (docs.px4.io, "ULog File Format"; checked against pyulog's
// output for real files), and the trajectory in a log.
//
// The parser covers the header, the flag bits (appended data at the offsets
// they give; an unknown incompatible flag is an error), formats with nested
// types and arrays (flattened as pyulog does: "q[0]", "a.b"), subscriptions of
// multi-instance topics, data, dropouts, info and multi-info messages,
// parameters (initial and changed) and default parameters, logged and tagged
// logged strings, and sync messages. Every length is checked: a message that
// runs past the end of the file, or a definition that references a type no
// format defines, is an eva::Error naming the file and the byte. A file cut
// short in its data section is an error too unless `keep_truncated` is set,
// which keeps what was read and counts the cut.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace eva::internal {

// A field of a flattened topic: its full name ("x", "q[3]", "a.b[0]"), basic
// type and byte offset in a sample.
struct UlogField {
  std::string name;
  std::string type;  // int8_t .. uint64_t, float, double, bool, char.
  size_t offset = 0;
  size_t size = 0;
};

// The samples of one subscription: a topic and its instance.
struct UlogSeries {
  std::string name;
  int multi_id = 0;
  std::vector<UlogField> fields;  // Trailing padding dropped.
  size_t sample_size = 0;         // Bytes per sample without trailing padding.
  std::string samples;            // sample_size bytes each.
  size_t count() const { return sample_size > 0 ? samples.size() / sample_size : 0; }
  const UlogField* Field(const std::string& name) const;
  // The value of a numeric field of sample i, as double.
  double Value(size_t i, const UlogField& field) const;
  // The timestamp of sample i (microseconds).
  uint64_t Timestamp(size_t i) const;
};

struct UlogLoggedString {
  int level = 0;  // 0 EMERG .. 7 DEBUG.
  int tag = -1;   // Tagged strings' tag; -1 for plain ones.
  uint64_t timestamp_us = 0;
  std::string text;
};

struct UlogDropout {
  uint64_t timestamp_us = 0;  // The last timestamp before it.
  int duration_ms = 0;
};

struct UlogFile {
  int version = 0;
  uint64_t start_us = 0;                     // The header's timestamp.
  uint64_t last_us = 0;                      // The latest timestamp of a data message.
  std::map<std::string, std::string> info;   // Key -> value as text.
  std::map<std::string, int> info_multiple;  // Key -> number of messages.
  std::map<std::string, double> parameters;  // Initial values.
  int changed_parameters = 0;
  int default_parameters = 0;
  std::vector<UlogDropout> dropouts;
  std::vector<UlogLoggedString> logged;
  std::vector<UlogSeries> series;  // In subscription order.
  bool appended = false;           // Data appended at the flag bits' offsets.
  int corrupt_messages = 0;        // Data of a size its format does not allow.
  bool truncated = false;          // Cut short (kept with keep_truncated).
};

// Throws eva::Error naming the file for anything malformed (above).
UlogFile ReadUlog(const std::string& path, bool keep_truncated = false);

// The series of topic `name` and instance, or null.
const UlogSeries* FindUlogSeries(const UlogFile& file, const std::string& name, int multi_id);

// "EMERGENCY" .. "DEBUG", as pyulog names the log levels.
std::string UlogLevelName(int level);

}  // namespace eva::internal
