// ROS1 bag files at the record level (rosbag_file.h): the checks, and the
// index rebuilt from the whole chunks.
#include "rosbag_file.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <vector>

#include "byte_reader.h"
#include "decompression.h"
#include "eva/common/error.h"
#include "eva/common/mapped_file.h"

namespace eva::internal {
namespace {

// Every length read must fit in the file (or in its chunk); a chunk is
// decompressed as rosbag would (none, bz2, lz4) to its stated size, at most
// kMaxChunkBytes, and walked record by record; every index entry must point
// at the start of a record of its chunk. Real bags may hold unused bytes
// between top-level records, so a bag with an index is not walked end to end.
constexpr uint64_t kMaxHeaderBytes = 64u << 20;
constexpr uint64_t kMaxChunkBytes = 1u << 30;
constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicBytes = sizeof(kMagic) - 1;
// The records' ops.
constexpr char kOpMessage = 0x02, kOpFileHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
               kOpChunkInfo = 0x06, kOpConnection = 0x07;
constexpr uint64_t kFileHeaderBytes = 4096;  // As rosbag pads it.

// The u32 or u64 (width 4 or 8) at `at` of `bytes`, which hold it.
uint64_t ReadLittleEndian(std::string_view bytes, size_t at, int width) {
  return width == 8 ? LittleEndianAt<uint64_t>(bytes, at, "a ROS1 bag field")
                    : LittleEndianAt<uint32_t>(bytes, at, "a ROS1 bag field");
}

std::string LittleEndian(uint64_t v, int width) {
  std::string out(static_cast<size_t>(width), '\0');
  for (int i = 0; i < width; ++i) out[static_cast<size_t>(i)] = static_cast<char>(v >> (8 * i));
  return out;
}

// A header field, and a record of a header's fields and its data.
std::string Field(const std::string& name, const std::string& value) {
  return LittleEndian(name.size() + 1 + value.size(), 4) + name + "=" + value;
}
std::string RecordBytes(const std::string& header, const std::string& data) {
  return LittleEndian(header.size(), 4) + header + LittleEndian(data.size(), 4) + data;
}

std::string FileHeaderRecord(uint64_t index_pos, uint64_t connections, uint64_t chunks) {
  const std::string header = Field("op", std::string(1, kOpFileHeader)) +
                             Field("index_pos", LittleEndian(index_pos, 8)) +
                             Field("conn_count", LittleEndian(connections, 4)) +
                             Field("chunk_count", LittleEndian(chunks, 4));
  return RecordBytes(header, std::string(kFileHeaderBytes - 8 - header.size(), ' '));
}

// A time field (u32 seconds, u32 nanoseconds) as one number, for ordering.
uint64_t TimeKey(std::string_view time) {
  return (ReadLittleEndian(time, 0, 4) << 32) | ReadLittleEndian(time, 4, 4);
}

// What records are read from: the mapped file, or a chunk's bytes,
// uncompressed, in memory.
class ByteSource {
 public:
  explicit ByteSource(std::string_view file) : bytes_(file) {}
  // `chunk_at`: where the chunk's record is in the file.
  ByteSource(std::string_view chunk, uint64_t chunk_at)
      : bytes_(chunk), chunk_at_(chunk_at), in_chunk_(true) {}
  uint64_t size() const { return bytes_.size(); }
  // Where byte `at` is, for messages.
  std::string Place(uint64_t at) const {
    const std::string place = "record at byte " + std::to_string(at);
    if (!in_chunk_) return place;
    return place + " of the chunk at byte " + std::to_string(chunk_at_) + ", uncompressed";
  }
  // Bytes [at, at + n), which the caller has checked lie within size().
  std::string_view Bytes(uint64_t at, uint64_t n) const { return bytes_.substr(at, n); }

 private:
  std::string_view bytes_;
  uint64_t chunk_at_ = 0;
  bool in_chunk_ = false;
};

class BagFile {
 public:
  explicit BagFile(const std::string& path) : path_(path), mapped_(path) {
    if (!mapped_.ok()) throw Error(path + ": cannot open the bag");
    file_size_ = mapped_.bytes().size();
    const ByteSource file(mapped_.bytes());
    if (file_size_ < kMagicBytes || file.Bytes(0, kMagicBytes) != kMagic) {
      throw Error(path_ + ": not a ROS1 bag (no '#ROSBAG V2.0' line)");
    }
  }

  bool Check() {
    const ByteSource file(mapped_.bytes());
    const Record header = Read(file, kMagicBytes, file_size_);
    const uint64_t index_pos = Number(header, "index_pos", 8);
    const uint64_t connections = Number(header, "conn_count", 4);
    const uint64_t chunks = Number(header, "chunk_count", 4);
    if (index_pos == 0) return false;
    uint64_t at = index_pos;
    for (uint64_t k = 0; k < connections + chunks; ++k) {
      if (!Fits(file, at, file_size_)) return false;  // The index cut off.
      const Record r = Read(file, at, file_size_);
      if (k >= connections) {
        // The chunk, then one index record per connection in it.
        std::vector<uint64_t> record_starts;
        uint64_t index = CheckChunk(file, Number(r, "chunk_pos", 8), &record_starts);
        const uint64_t indexed = Number(r, "count", 4);
        for (uint64_t c = 0; c < indexed; ++c) {
          const Record entries = Read(file, index, file_size_);
          CheckIndexEntries(file, entries, record_starts);
          index = entries.end;
        }
      }
      at = r.end;
    }
    return true;
  }

  BagRecovery Reindex(const std::string& out_path) {
    const ByteSource file(mapped_.bytes());
    const Record header = Read(file, kMagicBytes, file_size_);
    BagRecovery recovery;
    recovery.index_missing = Number(header, "index_pos", 8) == 0;
    recovery.file_size = file_size_;
    recovery.lost_from = file_size_;
    std::vector<Chunk> chunks;
    bool in_old_index = false;  // Past the chunks, in the index of a bag cut short.
    uint64_t at = header.end;
    while (at < file_size_ && Fits(file, at, file_size_)) {
      try {
        const Record r = Read(file, at, file_size_);
        const std::string op = Op(r);
        if (op == std::string(1, kOpConnection)) {
          AddConnection(file, r);
        } else if (op == std::string(1, kOpChunkInfo)) {
          in_old_index = true;
        } else if (op == std::string(1, kOpChunk)) {
          if (Number(r, "size", 4) == 0) break;  // A chunk never finished.
          chunks.push_back(ReadChunk(file, r));
        }
        at = r.end;
      } catch (const Error&) {
        break;  // A record that does not parse, a chunk that does not decompress.
      }
    }
    // What is whole ends at `at`: the old index of a bag cut short holds no
    // message.
    if (at < file_size_ && !in_old_index) recovery.lost_from = at;
    // The bag: the header, each chunk as it was followed by the index
    // records of its messages on the connections known, then the index: the
    // connections and the chunk infos, at index_pos.
    std::string out = kMagic + FileHeaderRecord(0, 0, 0);
    std::string chunk_infos;
    for (const Chunk& c : chunks) {
      const uint64_t position = out.size();
      out += c.record;
      std::string counts;
      for (const auto& [id, entries] : c.entries) {
        if (connections_.count(id) == 0) continue;
        const uint64_t count = entries.size() / 12;
        out += RecordBytes(
            Field("op", std::string(1, kOpIndex)) + Field("ver", LittleEndian(1, 4)) +
                Field("conn", LittleEndian(id, 4)) + Field("count", LittleEndian(count, 4)),
            entries);
        counts += LittleEndian(id, 4) + LittleEndian(count, 4);
        recovery.messages += static_cast<int64_t>(count);
      }
      chunk_infos += RecordBytes(
          Field("op", std::string(1, kOpChunkInfo)) + Field("ver", LittleEndian(1, 4)) +
              Field("chunk_pos", LittleEndian(position, 8)) + Field("start_time", c.start_time) +
              Field("end_time", c.end_time) + Field("count", LittleEndian(counts.size() / 8, 4)),
          counts);
    }
    recovery.chunks = static_cast<int64_t>(chunks.size());
    const uint64_t index_pos = out.size();
    for (const auto& [id, c] : connections_) {
      out += RecordBytes(Field("op", std::string(1, kOpConnection)) +
                             Field("conn", LittleEndian(id, 4)) + Field("topic", c.topic),
                         c.data);
    }
    out += chunk_infos;
    const std::string header_record =
        FileHeaderRecord(index_pos, connections_.size(), chunks.size());
    out.replace(kMagicBytes, header_record.size(), header_record);
    std::ofstream f(out_path, std::ios::binary);
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f.flush()) {
      throw Error(out_path + ": cannot write the reindexed copy of " + path_ + " (" +
                  std::to_string(out.size()) + " bytes)");
    }
    return recovery;
  }

 private:
  struct Record {
    std::string place;  // ByteSource::Place of its start.
    uint64_t at = 0, data_at = 0, data_length = 0, end = 0;
    std::map<std::string, std::string> fields;
  };
  struct Connection {
    std::string topic;
    std::string data;  // The connection header (type, md5sum, definition, ...).
  };
  // A whole chunk: its record as it is, and its messages' index entries.
  struct Chunk {
    std::string record;
    std::map<uint32_t, std::string> entries;  // Per connection: (time, offset) entries.
    std::string start_time, end_time;         // Time fields (of its messages).
  };

  static std::string Op(const Record& r) {
    const auto op = r.fields.find("op");
    return op == r.fields.end() ? "" : op->second;
  }

  // Whether the record at `at` of `source` ends by `end` (else the file was
  // cut short within it, or a length is corrupt).
  bool Fits(const ByteSource& source, uint64_t at, uint64_t end) const {
    if (at > end || end - at < 8) return false;
    const uint64_t header_length = ReadLittleEndian(source.Bytes(at, 4), 0, 4);
    if (header_length > end - at - 8) return false;
    const uint64_t data_length = ReadLittleEndian(source.Bytes(at + 4 + header_length, 4), 0, 4);
    return data_length <= end - at - 8 - header_length;
  }

  void AddConnection(const ByteSource& source, const Record& r) {
    const uint32_t id = static_cast<uint32_t>(Number(r, "conn", 4));
    const auto topic = r.fields.find("topic");
    if (topic == r.fields.end()) Fail(r.place, "a connection without a topic");
    connections_.emplace(
        id, Connection{topic->second, std::string(source.Bytes(r.data_at, r.data_length))});
  }

  // The chunk record `chunk`, walked: its connections are added, its
  // messages indexed.
  Chunk ReadChunk(const ByteSource& file, const Record& chunk) {
    std::string storage;
    const std::string_view bytes = ChunkBytes(file, chunk, &storage);
    const ByteSource inner(bytes, chunk.at);
    Chunk out;
    for (uint64_t offset = 0; offset < bytes.size();) {
      const Record r = Read(inner, offset, bytes.size());
      const std::string op = Op(r);
      if (op == std::string(1, kOpConnection)) AddConnection(inner, r);
      if (op == std::string(1, kOpMessage)) {
        const uint32_t id = static_cast<uint32_t>(Number(r, "conn", 4));
        const auto time = r.fields.find("time");
        if (time == r.fields.end() || time->second.size() != 8) Fail(r.place, "no time field");
        out.entries[id] += time->second + LittleEndian(offset, 4);
        if (out.start_time.empty() || TimeKey(time->second) < TimeKey(out.start_time)) {
          out.start_time = time->second;
        }
        if (out.end_time.empty() || TimeKey(time->second) > TimeKey(out.end_time)) {
          out.end_time = time->second;
        }
      }
      offset = r.end;
    }
    if (out.start_time.empty()) out.start_time = out.end_time = std::string(8, '\0');
    out.record = std::string(file.Bytes(chunk.at, chunk.end - chunk.at));
    return out;
  }

  [[noreturn]] void Fail(const std::string& place, const std::string& why) const {
    throw Error(path_ + ": not a readable ROS1 bag (" + place + ": " + why + ")");
  }

  // The record at `at` of `source`, which must end by `end`.
  Record Read(const ByteSource& source, uint64_t at, uint64_t end) const {
    Record r;
    r.place = source.Place(at);
    r.at = at;
    if (at > end || end - at < 8) Fail(r.place, "truncated");
    const uint64_t header_length = ReadLittleEndian(source.Bytes(at, 4), 0, 4);
    if (header_length > end - at - 8 || header_length > kMaxHeaderBytes) {
      Fail(r.place, "header length " + std::to_string(header_length) + " beyond the data");
    }
    const std::string_view header = source.Bytes(at + 4, header_length);
    r.data_at = at + 8 + header_length;
    r.data_length = ReadLittleEndian(source.Bytes(at + 4 + header_length, 4), 0, 4);
    if (r.data_length > end - r.data_at) {
      Fail(r.place, "data length " + std::to_string(r.data_length) + " beyond the data");
    }
    r.end = r.data_at + r.data_length;
    r.fields = Fields(r.place, header);
    const auto op = r.fields.find("op");
    if (op != r.fields.end() && op->second == std::string(1, '\x07')) {
      // A connection record's data is a header too (topic, type, ...).
      if (r.data_length > kMaxHeaderBytes) Fail(r.place, "connection header too long");
      Fields(r.place, source.Bytes(r.data_at, r.data_length));
    }
    return r;
  }

  // The [u32 length][name=value] fields of a header, which they must fill
  // exactly (ros::Header::parse trusts every length it reads).
  std::map<std::string, std::string> Fields(const std::string& place,
                                            std::string_view header) const {
    std::map<std::string, std::string> fields;
    size_t f = 0;
    while (f + 4 <= header.size()) {
      const uint64_t length = ReadLittleEndian(header, f, 4);
      if (length > header.size() - f - 4) Fail(place, "header field beyond the header");
      const std::string_view field = header.substr(f + 4, length);
      const size_t eq = field.find('=');
      if (eq != std::string::npos) {
        fields[std::string(field.substr(0, eq))] = std::string(field.substr(eq + 1));
      }
      f += 4 + length;
    }
    if (f != header.size()) Fail(place, "header fields do not fill the header");
    return fields;
  }

  uint64_t Number(const Record& r, const std::string& name, int width) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end() || it->second.size() != static_cast<size_t>(width)) {
      Fail(r.place, "no " + name + " field");
    }
    return ReadLittleEndian(it->second, 0, width);
  }

  // An index record's entries (u64 time, u32 offset) must each point at a
  // record of its chunk (rosbag parses a message record at each offset).
  void CheckIndexEntries(const ByteSource& file, const Record& r,
                         const std::vector<uint64_t>& record_starts) const {
    const uint64_t count = Number(r, "count", 4);
    if (r.data_length != count * 12) Fail(r.place, "index entries do not fill the record");
    const std::string_view data = file.Bytes(r.data_at, r.data_length);
    for (uint64_t e = 0; e < count; ++e) {
      if (!std::binary_search(record_starts.begin(), record_starts.end(),
                              ReadLittleEndian(data, e * 12 + 8, 4))) {
        Fail(r.place, "index entry not at a record of its chunk");
      }
    }
  }

  // A chunk's bytes, uncompressed, as rosbag reads them (in *storage, or,
  // uncompressed, in the file).
  std::string_view ChunkBytes(const ByteSource& file, const Record& chunk,
                              std::string* storage) const {
    const auto compression = chunk.fields.find("compression");
    if (compression == chunk.fields.end()) Fail(chunk.place, "chunk without compression");
    const uint64_t size = Number(chunk, "size", 4);
    const std::string_view data = file.Bytes(chunk.data_at, chunk.data_length);
    if (compression->second == "none") {
      if (size != chunk.data_length) Fail(chunk.place, "chunk size differs from its data");
      return data;
    }
    if (size > kMaxChunkBytes) {
      Fail(chunk.place, "chunk of " + std::to_string(size) + " bytes uncompressed");
    }
    Codec codec = Codec::kNone;
    if (compression->second == "bz2") {
      codec = Codec::kBz2;
    } else if (compression->second == "lz4") {
      codec = Codec::kRosLz4;
    } else {
      Fail(chunk.place, "unknown chunk compression '" + compression->second + "'");
    }
    const Decompression d = DecompressBuffer(codec, data, size, storage);
    if (!d.ok() || d.produced != size) {
      Fail(chunk.place, compression->second + " chunk that does not decompress to its size");
    }
    return *storage;
  }

  // Walks the chunk at `at`; *record_starts: the offsets of its records (in
  // its uncompressed bytes), increasing. Returns where its index records start.
  uint64_t CheckChunk(const ByteSource& file, uint64_t at,
                      std::vector<uint64_t>* record_starts) const {
    const Record chunk = Read(file, at, file_size_);
    std::string storage;
    const std::string_view bytes = ChunkBytes(file, chunk, &storage);
    const ByteSource inner(bytes, at);
    for (uint64_t offset = 0; offset < bytes.size();) {
      record_starts->push_back(offset);
      offset = Read(inner, offset, bytes.size()).end;
    }
    return chunk.end;
  }

  std::string path_;
  MappedFile mapped_;
  uint64_t file_size_ = 0;
  std::map<uint32_t, Connection> connections_;
};

}  // namespace

bool CheckBag(const std::string& path) { return BagFile(path).Check(); }

BagRecovery ReindexBag(const std::string& path, const std::string& out_path) {
  return BagFile(path).Reindex(out_path);
}

std::string BagRecovery::Describe() const {
  std::string out = index_missing ? "no index (a recording that was not closed): "
                                  : "its index cut off (the file cut short): ";
  out +=
      std::to_string(chunks) + " whole chunks of " + std::to_string(messages) + " messages read, ";
  if (lost_from >= file_size) return out + "nothing else lost";
  return out + "what follows byte " + std::to_string(lost_from) + " of " +
         std::to_string(file_size) + " is lost";
}

}  // namespace eva::internal
