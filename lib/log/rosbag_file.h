// ROS1 bag files (format 2.0) at the record level, internal to the log
// layer: the checks eva makes before Debian's rosbag_storage reads a bag,
// and the recovery of a bag whose index cannot be used.
//
// A bag is "#ROSBAG V2.0\n" and records of [u32 header length][header][u32
// data length][data]. The file header gives index_pos, conn_count and
// chunk_count; at index_pos come the connection and chunk-info records;
// each chunk info points to a chunk (its connection and message records,
// compressed with none, bz2 or lz4), which is followed by one index record
// per connection in it. A recorder writes the index when it closes the bag:
// a recording that was not closed (rosbag killed, the battery out) has
// index_pos 0, and a file cut short loses its index with its end. rosbag
// refuses both ("Bag unindexed"); `rosbag reindex` rebuilds the index from
// the chunks that are whole, and drops the rest.
#pragma once

#include <cstdint>
#include <string>

namespace eva::internal {

// Checks every length and offset rosbag_storage will trust (it asked for
// gigabytes or read past its buffers on corrupt ones: fuzz_rosbag found
// them), through the index. Throws eva::Error naming the file and the
// record. Returns false, without error, when the bag has no index
// (index_pos 0) or its index is cut off by the end of the file.
bool CheckBag(const std::string& path);

// What ReindexBag kept.
struct BagRecovery {
  bool index_missing = true;  // index_pos 0 (else: the index was cut off).
  int64_t chunks = 0;         // Whole chunks kept.
  int64_t messages = 0;       // Their messages.
  uint64_t lost_from = 0;     // Where what was not kept starts (file_size: nothing lost).
  uint64_t file_size = 0;
  // "no index (a recording that was not closed): 12 whole chunks of 340
  // messages read, what follows byte 81234 of 90000 is lost".
  std::string Describe() const;
};

// Writes to `out_path` the bag at `path` with its index rebuilt, as `rosbag
// reindex` rebuilds it: its whole chunks in order (each checked as CheckBag
// checks one and followed by its index records), then their connection and
// chunk-info records, and a file header that points at them. The first
// chunk cut short, that does not decompress, or that was never finished
// (size 0, as rosbag leaves the chunk it is writing) ends the recovery, and
// what follows it is lost. Throws eva::Error when the file is not a bag or
// `out_path` cannot be written.
BagRecovery ReindexBag(const std::string& path, const std::string& out_path);

}  // namespace eva::internal
