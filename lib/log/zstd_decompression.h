// zstd decompression, internal to the log layer, for the ROS 2 bags rosbag2
// compressed with its zstd plugin (the one it ships): compression_mode FILE
// compresses each storage file whole, as one zstd stream, into
// "<file>.zstd"; MESSAGE compresses each message's serialized data into
// one zstd frame. Through Debian's libzstd, block by block, so memory
// follows the output, never a size a corrupt frame declares.
#pragma once

#include <zstd.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace eva::internal {

// Whether `bytes` start with a zstd frame's magic number (28 b5 2f fd). No
// sqlite3 or MCAP file, and no CDR message (its first byte is 0), does.
bool IsZstd(std::string_view bytes);

// One decompression stream and its buffers, reused from call to call (a
// bag's messages are decompressed one by one). Not thread-safe.
class ZstdDecompressor {
 public:
  ZstdDecompressor();

  // Decompresses the zstd file at `path` into `out_path` (overwritten).
  // Throws eva::Error naming `path` when its data are not zstd, are corrupt,
  // end inside a frame (a file cut short) or decompress to more than
  // max_bytes, and naming `out_path` when it cannot be written (`disk_hint`
  // is added to that message).
  void DecompressFile(const std::string& path, const std::string& out_path,
                      const std::string& disk_hint, uint64_t max_bytes);

  // The decompressed bytes of `data` (one frame or more). Throws eva::Error
  // "<where>: ..." when they are corrupt, end inside a frame, or decompress
  // to more than max_bytes.
  std::string Decompress(std::string_view data, const std::string& where, uint64_t max_bytes);

 private:
  // Decompresses the chunks of input `next` returns (empty at the end),
  // handing each block produced to `write`; at most max_bytes.
  template <typename Next, typename Write>
  void Run(Next&& next, Write&& write, const std::string& where, uint64_t max_bytes);

  std::unique_ptr<ZSTD_DStream, size_t (*)(ZSTD_DStream*)> stream_;
  std::vector<char> in_, out_;  // A file's input, the output of a block.
};

}  // namespace eva::internal
