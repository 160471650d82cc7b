#include "mcap.h"

#include <algorithm>
#include <cstring>
#include <memory>

#include "byte_reader.h"
#include "crc32.h"
#include "decompression.h"
#include "eva/common/error.h"

namespace eva::internal {
namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
                  kChunk = 0x06, kChunkIndex = 0x08, kStatistics = 0x0B, kDataEnd = 0x0F;
constexpr size_t kRecordPrefix = 9;              // Opcode and length.
constexpr size_t kFooterRecord = 9 + 8 + 8 + 4;  // The footer record, whole.

std::string String(ByteReader* r) { return std::string(r->Bytes(r->U32())); }

}  // namespace

McapReader::McapReader(const std::string& path, bool keep_truncated, const std::string& name)
    : path_(name.empty() ? path : name), file_(path) {
  if (!file_.ok()) throw Error(path_ + ": cannot open the MCAP file");
  bytes_ = file_.bytes();
  if (bytes_.size() < sizeof(kMagic) || std::memcmp(bytes_.data(), kMagic, sizeof(kMagic)) != 0) {
    throw Error(path_ + ": not an MCAP file (no MCAP magic at its start)");
  }
  const bool complete =
      bytes_.size() >= 2 * sizeof(kMagic) + kRecordPrefix + kFooterRecord &&
      std::memcmp(bytes_.data() + bytes_.size() - sizeof(kMagic), kMagic, sizeof(kMagic)) == 0;
  if (!complete && !keep_truncated) {
    throw Error(path_ +
                ": truncated MCAP file (no magic at its end: the recording was cut short; " +
                "--skip-bad-rows reads the messages before the cut)");
  }
  ByteReader r(bytes_, path_);
  r.Seek(sizeof(kMagic));
  if (r.U8() != kHeader) r.Fail("the first record is not the Header");
  const uint64_t header_length = r.U64();
  r.Bytes(header_length);
  const size_t data_begin = r.position();
  if (!complete) {
    // No footer, so no summary: the records are scanned up to the first one
    // cut short.
    data_end_ = bytes_.size();
    truncated_at_ = Walk(bytes_, data_begin, data_end_, path_, nullptr, nullptr, true);
    return;
  }
  data_end_ = bytes_.size() - sizeof(kMagic) - kFooterRecord;
  ReadSummary();
  if (chunks_.empty() || channels_.empty()) {
    Walk(bytes_, data_begin, data_end_, path_, nullptr, nullptr);  // Channels by the scan.
  }
}

void McapReader::ReadSummary() {
  ByteReader f(bytes_, path_);
  const size_t footer = data_end_;
  f.Seek(footer);
  if (f.U8() != kFooter || f.U64() != 20) f.Fail("the last record is not the Footer");
  const uint64_t summary_start = f.U64(), summary_offset_start = f.U64();
  const uint32_t summary_crc = f.U32();
  if (summary_start == 0) return;
  const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer;
  if (summary_start >= footer || summary_end > footer || summary_end < summary_start) {
    throw Error(path_ + ": the footer's summary offsets (" + std::to_string(summary_start) + ", " +
                std::to_string(summary_offset_start) + ") lie outside the file");
  }
  if (summary_crc != 0) {
    const std::string_view covered(bytes_.data() + summary_start,
                                   footer + kRecordPrefix + 16 - summary_start);
    if (Crc32(covered) != summary_crc) throw Error(path_ + ": the summary's CRC does not match");
  }
  ByteReader r(bytes_, path_ + ": summary");
  r.Seek(summary_start);
  while (r.position() < summary_end) {
    const size_t at = r.position();
    const uint8_t opcode = r.U8();
    const uint64_t length = r.U64();
    if (length > summary_end - r.position()) {
      r.Fail("an impossible record length " + std::to_string(length) + " (record at byte " +
             std::to_string(at) + ")");
    }
    ByteReader c(r.Bytes(length), path_ + ": summary record at byte " + std::to_string(at));
    if (opcode == kSchema || opcode == kChannel) {
      Walk(bytes_, at, at + kRecordPrefix + length, path_, nullptr, nullptr);
    } else if (opcode == kChunkIndex) {
      c.U64();  // Message start and end times.
      c.U64();
      IndexedChunk chunk;
      chunk.offset = c.U64();
      chunk.length = c.U64();
      if (chunk.offset > data_end_ || chunk.length > data_end_ - chunk.offset ||
          chunk.length < kRecordPrefix) {
        c.Fail("a chunk index pointing outside the data section");
      }
      // Its message index offsets: a channel's where the chunk holds its
      // messages (none when the writer wrote no message indexes).
      ByteReader offsets(c.Bytes(c.U32()), c.what());
      while (!offsets.done()) {
        chunk.channels.push_back(offsets.U16());
        offsets.U64();
      }
      chunks_.push_back(std::move(chunk));
    } else if (opcode == kStatistics) {
      c.U64();
      c.U16();
      c.Skip(4 * 4 + 8 + 8);
      ByteReader map(c.Bytes(c.U32()), c.what());
      while (!map.done()) {
        const uint16_t channel = map.U16();
        statistics_counts_[channel] = static_cast<int64_t>(map.U64());
      }
    }
  }
  std::sort(chunks_.begin(), chunks_.end(),
            [](const IndexedChunk& a, const IndexedChunk& b) { return a.offset < b.offset; });
}

std::string_view McapReader::Chunk(std::string_view record, const std::string& where,
                                   bool cut_short, std::string* storage) const {
  ByteReader c(record, where);
  uint64_t size = 0, length = 0;
  uint32_t crc = 0;
  std::string compression;
  try {
    c.U64();  // Message start and end times.
    c.U64();
    size = c.U64();
    crc = c.U32();
    compression = String(&c);
    length = c.U64();
  } catch (const Error&) {
    if (cut_short) return "";  // Cut within its fields: nothing to read.
    throw;
  }
  const std::string_view records =
      c.Bytes(cut_short ? std::min<uint64_t>(length, c.left()) : length);
  // What the compressed bytes there are can hold (not the length a chunk
  // cut short declares: fuzz_mcap asked for 4 GB so). Cut short, the
  // records are decompressed up to it.
  const uint64_t most = std::min<uint64_t>(
      uint64_t{1} << 32, 1000 * static_cast<uint64_t>(records.size()) + (1 << 20));
  if (!cut_short && size > most) {
    throw Error(where + ": an impossible uncompressed size of " + std::to_string(size) +
                " bytes for " + std::to_string(records.size()) + " compressed");
  }
  const size_t capacity = static_cast<size_t>(std::min(size, most));
  // Cut short, the records decompress as far as their bytes go (the
  // decompressors stop at the last whole block) and the CRC cannot be
  // checked.
  std::string& out = *storage;
  std::string_view result;
  if (compression.empty()) {
    if (!cut_short && records.size() != size) {
      throw Error(where + ": its size does not match its records");
    }
    result = records.substr(0, capacity);  // In place: not copied.
  } else if (compression == "zstd") {
    const Decompression d = DecompressBuffer(Codec::kZstd, records, capacity, &out);
    if (!cut_short && (!d.error.empty() || d.produced != size)) {
      throw Error(where + ": the zstd chunk does not decompress (" +
                  (!d.error.empty() ? d.error
                                    : "to " + std::to_string(d.produced) + " of " +
                                          std::to_string(size) + " bytes") +
                  ")");
    }
    result = out;
  } else if (compression == "lz4") {
    const Decompression d = DecompressBuffer(Codec::kLz4Frame, records, capacity, &out);
    if (!cut_short && !d.error.empty()) {
      throw Error(where + ": the lz4 chunk does not decompress (" + d.error + ")");
    }
    if (!cut_short && d.produced != size) {
      throw Error(where + ": the lz4 chunk decompresses to " + std::to_string(d.produced) +
                  " bytes, not " + std::to_string(size));
    }
    result = out;
  } else {
    throw Error(where + ": unknown chunk compression '" + compression + "' (none, lz4, zstd)");
  }
  if (!cut_short && crc != 0 && Crc32(result) != crc) {
    throw Error(where + ": the chunk's CRC does not match its records");
  }
  return result;
}

size_t McapReader::Walk(std::string_view data, size_t begin, size_t end, const std::string& where,
                        const std::set<uint16_t>* channels,
                        const std::function<void(const McapMessage&)>* visit, bool cut_ends) {
  ByteReader r(reinterpret_cast<const uint8_t*>(data.data()), end, where);
  r.Seek(begin);
  while (!r.done()) {
    const size_t at = r.position();
    if (cut_ends &&
        (r.left() < kRecordPrefix || r.ReadAt<uint64_t>(at + 1) > r.left() - kRecordPrefix)) {
      // The record cut short ends the walk; of a chunk, the records whole
      // before the cut are read.
      if (r.left() > kRecordPrefix && static_cast<uint8_t>(data[at]) == kChunk) {
        const std::string cut_where =
            where + ": chunk at byte " + std::to_string(at) + " (cut short)";
        std::string storage;
        const std::string_view records = Chunk(
            data.substr(at + kRecordPrefix, r.left() - kRecordPrefix), cut_where, true, &storage);
        Walk(records, 0, records.size(), cut_where, channels, visit, true);
        truncated_in_chunk_ = true;
      }
      return at;
    }
    if (r.left() < kRecordPrefix) r.Fail("a truncated record");
    const uint8_t opcode = r.U8();
    const uint64_t length = r.U64();
    if (length > r.left()) {
      r.Fail("an impossible record length " + std::to_string(length) + " (record at byte " +
             std::to_string(at) + ", " + std::to_string(r.left()) + " bytes left)");
    }
    const std::string record_where = where + ": record at byte " + std::to_string(at);
    ByteReader c(r.Bytes(length), record_where);
    switch (opcode) {
      case kSchema: {
        const uint16_t id = c.U16();
        std::string name = String(&c), encoding = String(&c);
        schemas_[id] = {std::move(name), std::move(encoding)};
        break;
      }
      case kChannel: {
        McapChannel ch;
        ch.id = c.U16();
        const uint16_t schema = c.U16();
        ch.topic = String(&c);
        ch.message_encoding = String(&c);
        const auto s = schemas_.find(schema);
        if (schema != 0 && s == schemas_.end()) {
          c.Fail("a channel whose schema " + std::to_string(schema) + " comes nowhere before it");
        }
        if (s != schemas_.end()) std::tie(ch.schema_name, ch.schema_encoding) = s->second;
        channels_[ch.id] = ch;
        break;
      }
      case kMessage: {
        McapMessage m;
        m.channel_id = c.U16();
        c.U32();  // Sequence.
        m.log_time_ns = c.U64();
        c.U64();  // Publish time.
        m.data = c.Bytes(c.left());
        if (channels_.count(m.channel_id) == 0) {
          c.Fail("a message on channel " + std::to_string(m.channel_id) +
                 " defined nowhere before it");
        }
        if (visit != nullptr && (channels->empty() || channels->count(m.channel_id) != 0)) {
          (*visit)(m);
        }
        break;
      }
      case kChunk: {
        std::string storage;
        const std::string_view records =
            Chunk(c.Bytes(length), record_where + " (chunk)", false, &storage);
        Walk(records, 0, records.size(), record_where + " (chunk)", channels, visit);
        break;
      }
      case kDataEnd: {
        const uint32_t crc = c.U32();
        if (crc != 0 && Crc32(std::string_view(bytes_.data(), at)) != crc) {
          throw Error(path_ + ": the data section's CRC does not match");
        }
        return end;  // The summary follows.
      }
      default:
        break;  // Message indexes, attachments, metadata, private records.
    }
  }
  return end;
}

std::map<uint16_t, int64_t> McapReader::MessageCounts() {
  if (!statistics_counts_.empty()) return statistics_counts_;
  std::map<uint16_t, int64_t> counts;
  ForEachMessage({}, [&](const McapMessage& m) { ++counts[m.channel_id]; });
  return counts;
}

void McapReader::ForEachMessage(const std::set<uint16_t>& channels,
                                const std::function<void(const McapMessage&)>& visit) {
  if (chunks_.empty()) {
    Walk(bytes_, sizeof(kMagic), data_end_, path_, &channels, &visit, truncated());
    return;
  }
  for (const IndexedChunk& chunk : chunks_) {
    // A chunk whose index lists its channels, none of them wanted, is
    // skipped unread (a camera's chunks, when a pose topic is read).
    if (!channels.empty() && !chunk.channels.empty() &&
        std::none_of(chunk.channels.begin(), chunk.channels.end(),
                     [&](uint16_t id) { return channels.count(id) != 0; })) {
      continue;
    }
    const uint64_t offset = chunk.offset, length = chunk.length;
    ByteReader r(bytes_, path_);
    r.Seek(static_cast<size_t>(offset));
    if (r.U8() != kChunk || r.U64() + kRecordPrefix != length) {
      r.Fail("the chunk index points at no chunk of its length");
    }
    Walk(bytes_, static_cast<size_t>(offset), static_cast<size_t>(offset + length), path_,
         &channels, &visit);
  }
}

McapWriter::McapWriter(std::vector<McapTopic> topics) : topics_(std::move(topics)) {
  const auto record = [this](uint8_t opcode, const std::string& content) {
    data_.push_back(static_cast<char>(opcode));
    const uint64_t n = content.size();
    data_.append(reinterpret_cast<const char*>(&n), sizeof(n));
    data_ += content;
  };
  for (size_t i = 0; i < topics_.size(); ++i) {
    const uint16_t id = static_cast<uint16_t>(i + 1);
    std::string schema(reinterpret_cast<const char*>(&id), 2);
    const auto str = [](std::string* out, const std::string& s) {
      const uint32_t n = static_cast<uint32_t>(s.size());
      out->append(reinterpret_cast<const char*>(&n), 4);
      *out += s;
    };
    str(&schema, topics_[i].type);
    str(&schema, "ros2msg");
    str(&schema, topics_[i].schema);
    record(kSchema, schema);
    std::string channel(reinterpret_cast<const char*>(&id), 2);
    channel.append(reinterpret_cast<const char*>(&id), 2);  // Its schema.
    str(&channel, topics_[i].topic);
    str(&channel, "cdr");
    const uint32_t no_metadata = 0;
    channel.append(reinterpret_cast<const char*>(&no_metadata), 4);
    record(kChannel, channel);
  }
  definitions_ = data_.size();
}

void McapWriter::Add(size_t topic, uint64_t log_time_ns, const std::string& cdr) {
  const uint16_t channel = static_cast<uint16_t>(topic + 1);
  const uint32_t sequence = static_cast<uint32_t>(counts_[channel]++);
  data_.push_back(static_cast<char>(kMessage));
  const uint64_t length = 2 + 4 + 8 + 8 + cdr.size();
  data_.append(reinterpret_cast<const char*>(&length), 8);
  data_.append(reinterpret_cast<const char*>(&channel), 2);
  data_.append(reinterpret_cast<const char*>(&sequence), 4);
  data_.append(reinterpret_cast<const char*>(&log_time_ns), 8);
  data_.append(reinterpret_cast<const char*>(&log_time_ns), 8);
  data_ += cdr;
  if (messages_ == 0 || log_time_ns < first_ns_) first_ns_ = log_time_ns;
  last_ns_ = std::max(last_ns_, log_time_ns);
  ++messages_;
}

std::string McapWriter::Finish() {
  std::string out(kMagic, sizeof(kMagic));
  const auto put = [&out](const void* v, size_t n) {
    out.append(reinterpret_cast<const char*>(v), n);
  };
  const auto record = [&](uint8_t opcode, const std::string& content) {
    out.push_back(static_cast<char>(opcode));
    const uint64_t n = content.size();
    put(&n, 8);
    out += content;
  };
  const auto str = [](std::string* s, const std::string& v) {
    const uint32_t n = static_cast<uint32_t>(v.size());
    s->append(reinterpret_cast<const char*>(&n), 4);
    *s += v;
  };
  std::string header;
  str(&header, "ros2");
  str(&header, "eva");
  record(kHeader, header);
  out += data_;
  const uint32_t data_crc = Crc32(out);
  record(kDataEnd, std::string(reinterpret_cast<const char*>(&data_crc), 4));
  const uint64_t summary_start = out.size();
  // The summary: the schemas and channels again, then the statistics.
  out += data_.substr(0, definitions_);
  std::string statistics;
  const auto put_s = [&statistics](const void* v, size_t n) {
    statistics.append(reinterpret_cast<const char*>(v), n);
  };
  const uint16_t schemas = static_cast<uint16_t>(topics_.size());
  const uint32_t channels = static_cast<uint32_t>(topics_.size()), zero = 0;
  put_s(&messages_, 8);
  put_s(&schemas, 2);
  put_s(&channels, 4);
  put_s(&zero, 4);  // Attachments.
  put_s(&zero, 4);  // Metadata.
  put_s(&zero, 4);  // Chunks.
  put_s(&first_ns_, 8);
  put_s(&last_ns_, 8);
  const uint32_t map_bytes = static_cast<uint32_t>(counts_.size() * 10);
  put_s(&map_bytes, 4);
  for (const auto& [channel, count] : counts_) {
    put_s(&channel, 2);
    put_s(&count, 8);
  }
  record(kStatistics, statistics);
  // The footer: the summary's CRC covers it up to summary_offset_start.
  out.push_back(static_cast<char>(kFooter));
  const uint64_t footer_length = 20, no_offsets = 0;
  put(&footer_length, 8);
  put(&summary_start, 8);
  put(&no_offsets, 8);
  const uint32_t summary_crc = Crc32(std::string_view(out).substr(summary_start));
  put(&summary_crc, 4);
  out.append(kMagic, sizeof(kMagic));
  return out;
}

namespace {

constexpr char kSeparator[] =
    "================================================================================\n";

std::string Dependencies() {
  return std::string(kSeparator) +
         "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kSeparator +
         "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" + kSeparator +
         "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n" + kSeparator +
         "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + kSeparator +
         "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
}

}  // namespace

std::string OdometrySchema() {
  return std::string(
             "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance "
             "pose\ngeometry_msgs/TwistWithCovariance twist\n") +
         Dependencies() + kSeparator +
         "MSG: geometry_msgs/PoseWithCovariance\nPose pose\nfloat64[36] covariance\n" + kSeparator +
         "MSG: geometry_msgs/TwistWithCovariance\nTwist twist\nfloat64[36] covariance\n" +
         kSeparator + "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular\n" + kSeparator +
         "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
}

std::string PathSchema() {
  return std::string("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n") +
         Dependencies() + kSeparator +
         "MSG: geometry_msgs/PoseStamped\nstd_msgs/Header header\nPose pose\n";
}

}  // namespace eva::internal
