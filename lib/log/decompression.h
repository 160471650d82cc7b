// Decompression of the log containers' compressed blocks, internal to the
// log layer: one bounded decompressor for MCAP chunks (none, zstd, lz4
// frames), ROS1 bag chunks (none, bz2, roslz4) and rosbag2's zstd plugin
// (compression_mode FILE: each storage file compressed whole, as one zstd
// stream, into "<file>.zstd"; MESSAGE: each message's data one zstd frame).
// Through Debian's libzstd, liblz4, libbz2 and rosbag's roslz4, into memory
// that follows the output, never a size a corrupt block declares: at most
// `capacity` bytes are produced. The decompressor reports what happened
// (Decompression); each container says what that means for its file.
#pragma once

#include <zstd.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace eva::internal {

enum class Codec { kNone, kZstd, kLz4Frame, kRosLz4, kBz2 };

// What a decompression produced, and why it stopped.
struct Decompression {
  uint64_t produced = 0;   // Bytes.
  bool whole = false;      // The input decoded to its end, ending with a whole frame or block.
  bool too_large = false;  // It would have produced more than the capacity.
  std::string error;       // The codec's reason for refusing corrupt data ("" if none).
  bool ok() const { return whole && !too_large && error.empty(); }
};

// Whether `bytes` start with a zstd frame's magic number (28 b5 2f fd). No
// sqlite3 or MCAP file, and no CDR message (its first byte is 0), does.
bool IsZstd(std::string_view bytes);

// `input` decompressed into *out (resized to what was produced: of input cut
// short, what its whole blocks hold). kNone copies at most `capacity` bytes.
Decompression DecompressBuffer(Codec codec, std::string_view input, uint64_t capacity,
                               std::string* out);

// A zstd decompression stream and its buffers, reused from call to call (a
// bag's messages are decompressed one by one). Not thread-safe.
class ZstdStream {
 public:
  ZstdStream();
  // Decompresses the chunks of input `next` returns (empty at the end),
  // handing each block produced to `write`; stops at corrupt data or at
  // `capacity` bytes.
  Decompression Run(const std::function<std::string_view()>& next,
                    const std::function<void(const char*, size_t)>& write, uint64_t capacity);
  // The same for one buffer, into *out (resized to what was produced),
  // decoded in place: zstd then decodes a frame whose size it knows
  // straight into *out, without its window buffer (as fast as memcpy on
  // incompressible data; through blocks, MCAP's chunks took 6x longer).
  Decompression RunInto(std::string_view input, uint64_t capacity, std::string* out);

 private:
  std::unique_ptr<ZSTD_DStream, size_t (*)(ZSTD_DStream*)> stream_;
  std::vector<char> out_;  // The output of a block.
};

// rosbag2's zstd plugin: files and messages, with its errors as sentences.
class ZstdDecompressor {
 public:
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
  ZstdStream stream_;
};

}  // namespace eva::internal
