// ROS 2 bags, internal to the log layer: a bag folder (metadata.yaml and the
// .db3 or .mcap files it names), a single sqlite3 file (.db3, through
// Debian's libsqlite3: its `topics` and `messages` tables) or a single MCAP
// file (mcap.h), through their storage plugins (ros2_storage.h). Messages are CDR (cdr.h); the
// trajectory follows the rules of pose_messages.h, TF included.
//
// Bags rosbag2 compressed (decompression.h) are read too, recognised by
// their data, with or without metadata.yaml: a storage file compressed whole
// ("<file>.db3.zstd", compression_mode FILE) is decompressed into a
// temporary file in TMPDIR (TemporaryFile), removed with the bag; messages
// compressed one by one (MESSAGE) are decompressed as they are read.
// metadata.yaml's compression_mode must be "", NONE, FILE or MESSAGE, and
// its compression_format "" or zstd.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "decompression.h"
#include "eva/log/log_info.h"
#include "eva/log/trajectory_io.h"
#include "ros2_storage.h"
#include "row_validator.h"
#include "temporary_file.h"

namespace eva::internal {

class Ros2Bag {
 public:
  // Throws eva::Error naming the file: not a bag, a missing file, no
  // `messages` table, an MCAP file cut short (unless keep_truncated:
  // mcap.h), ...
  explicit Ros2Bag(const std::string& path, bool keep_truncated = false);
  ~Ros2Bag();

  const std::map<std::string, Ros2Topic>& topics() const { return topics_; }
  // Every message of `topics` in order of log time (nanoseconds), its data
  // decompressed where rosbag2 compressed it. Throws eva::Error naming the
  // file and the message when that data does not decompress.
  void ForEachMessage(const std::set<std::string>& topics,
                      const std::function<void(const std::string& topic, int64_t log_time_ns,
                                               std::string_view)>& visit);
  // Per topic: count, first and last log times (and, for Compression,
  // whether messages are compressed). Reads no message data of a sqlite3
  // file but each topic's first.
  std::vector<LogTopicInfo> TopicInfo();
  // With keep_truncated: one line per file cut short, naming it and where.
  std::vector<std::string> Truncations() const;
  // "" for a bag stored as it is, else how rosbag2 compressed it: "zstd,
  // each file (2 of 2 decompressed into TMPDIR)", "zstd, each message" (by
  // metadata.yaml, or by the messages TopicInfo saw).
  std::string Compression() const;

 private:
  // Opens the storage file at `path`, decompressed first when it is zstd.
  void OpenFile(const std::string& path, bool keep_truncated);
  std::string path_;
  std::string metadata_compression_mode_;  // metadata.yaml's, lower case.
  int compressed_files_ = 0;
  bool compressed_messages_ = false;  // Seen by TopicInfo.
  // Decompressed copies of the files compressed whole; destroyed after
  // files_, which reads them.
  std::vector<std::unique_ptr<TemporaryFile>> decompressed_;
  std::vector<std::unique_ptr<Ros2Storage>> files_;  // ros2_storage.h
  ZstdDecompressor zstd_;
  std::map<std::string, Ros2Topic> topics_;
};

Trajectory ReadRos2Bag(const std::string& path, const TrajectoryReadOptions& options,
                       RowValidator* validator, TrajectoryReadSummary* summary);

}  // namespace eva::internal
