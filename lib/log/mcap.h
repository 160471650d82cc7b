// MCAP files (mcap.dev, format version 0), internal to the log layer: a
// reader and a writer of the published specification.
//
// Reading: the file is mapped, not copied (mapped_file.h). The leading and
// trailing magic, the header and the footer are checked; a file without the
// trailing magic (a recording cut short: its writer killed, the disk full)
// is an error, or with keep_truncated its records are scanned from the
// start up to the first one cut short, and truncated() says so (of a chunk
// cut short, the records its bytes hold whole are read: zstd and lz4
// decompress block by block). With a summary section holding Chunk Index
// records, the chunks are read through it (each must lie inside the file
// and be a Chunk record of the length the index gives), and a chunk whose
// index names its channels, none of them asked for, is skipped unread;
// otherwise the data section is scanned record by record up to Data End.
// Chunks are stored (and read where they lie), lz4 (frame format, Debian's
// liblz4) or zstd (Debian's libzstd) compressed; every CRC present over
// what is read (a chunk's uncompressed records, the data section when
// scanned, the summary) is checked. A record longer than what is left of
// the file or of its chunk, an unknown compression, a chunk that does not
// decompress to its stated size, or a CRC that does not match is an
// eva::Error naming the file and the byte.
//
// Writing: an unchunked file (profile ros2, CDR messages) with a summary
// section of its schemas, channels and statistics, CRCs filled in.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "eva/common/mapped_file.h"

namespace eva::internal {

struct McapChannel {
  uint16_t id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr" for ROS 2.
  std::string schema_name;       // "nav_msgs/msg/Odometry".
  std::string schema_encoding;   // "ros2msg".
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint64_t log_time_ns = 0;
  std::string_view data;  // Valid during the callback.
};

class McapReader {
 public:
  // Reads the file and its channels (from the summary, else the scan).
  // Errors and path() name the file by `name` (a decompressed copy's
  // original), or by `path` when it is empty.
  explicit McapReader(const std::string& path, bool keep_truncated = false,
                      const std::string& name = "");

  const std::string& path() const { return path_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  // With keep_truncated: whether the file was cut short, where its first
  // record cut short starts (its size when only the summary was lost),
  // whether that record is a chunk (whose records before the cut are read),
  // and the file's size.
  bool truncated() const { return truncated_at_ != 0; }
  size_t truncated_at() const { return truncated_at_; }
  bool truncated_in_chunk() const { return truncated_in_chunk_; }
  size_t size() const { return bytes_.size(); }
  // Messages per channel (the statistics record's, else counted).
  std::map<uint16_t, int64_t> MessageCounts();
  // Every message of `channels` (all when empty), chunk by chunk in file
  // order.
  void ForEachMessage(const std::set<uint16_t>& channels,
                      const std::function<void(const McapMessage&)>& visit);

 private:
  void ReadSummary();
  // The records of [begin, end) of `data` (the file, or a chunk's records);
  // chunks are opened and walked; messages go to visit (when not null).
  // With cut_ends, a record cut short ends the walk (a chunk's records
  // whole before the cut are walked first). Returns where the walk ended:
  // the record cut short, else `end`.
  size_t Walk(std::string_view data, size_t begin, size_t end, const std::string& where,
              const std::set<uint16_t>* channels,
              const std::function<void(const McapMessage&)>* visit, bool cut_ends = false);
  // A chunk record's records, decompressed and checked; `cut_short`: the
  // record up to the end of the file, its records decompressed as far as
  // they go (unchecked).
  // Returns the records: in the file when the chunk is stored
  // uncompressed, else decompressed into *storage.
  std::string_view Chunk(std::string_view record, const std::string& where, bool cut_short,
                         std::string* storage) const;

  std::string path_;
  MappedFile file_;
  std::string_view bytes_;  // file_'s.
  std::map<uint16_t, McapChannel> channels_;
  std::map<uint16_t, std::pair<std::string, std::string>> schemas_;  // Name, encoding.
  struct IndexedChunk {
    uint64_t offset = 0, length = 0;
    std::vector<uint16_t> channels;  // Its messages' (empty: not known).
  };
  std::vector<IndexedChunk> chunks_;  // From the summary's chunk indexes.
  std::map<uint16_t, int64_t> statistics_counts_;
  size_t data_end_ = 0;      // Where the data section ends (its Data End record).
  size_t truncated_at_ = 0;  // 0: a complete file.
  bool truncated_in_chunk_ = false;
};

// A ROS 2 topic to write: its name and message type, and the schema text
// (ros2msg: the type's definition with its dependencies).
struct McapTopic {
  std::string topic;
  std::string type;  // "nav_msgs/msg/Odometry".
  std::string schema;
};

class McapWriter {
 public:
  explicit McapWriter(std::vector<McapTopic> topics);
  // `topic` indexes the constructor's topics.
  void Add(size_t topic, uint64_t log_time_ns, const std::string& cdr);
  // The file's bytes.
  std::string Finish();

 private:
  std::vector<McapTopic> topics_;
  std::string data_;        // Records after the header.
  size_t definitions_ = 0;  // Of data_: the schema and channel records.
  std::map<uint16_t, uint64_t> counts_;
  uint64_t first_ns_ = 0, last_ns_ = 0, messages_ = 0;
};

// The ros2msg schemas of the types eva writes.
std::string OdometrySchema();
std::string PathSchema();

}  // namespace eva::internal
