#include "decompression.h"

#include <bzlib.h>
#include <lz4frame.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "eva/common/error.h"

namespace eva::internal {
namespace {

constexpr unsigned char kZstdMagic[4] = {0x28, 0xb5, 0x2f, 0xfd};

// LZ4 frames (MCAP's chunks), decoded as far as the input goes.
Decompression Lz4Frame(std::string_view input, uint64_t capacity, std::string* out) {
  Decompression d;
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    d.error = "cannot create an lz4 decompression context";
    return d;
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> context(
      raw, LZ4F_freeDecompressionContext);
  out->resize(capacity);
  size_t produced = 0, consumed = 0, hint = 1;
  while (consumed < input.size() && produced < out->size()) {
    size_t dst = out->size() - produced, src = input.size() - consumed;
    hint = LZ4F_decompress(context.get(), out->data() + produced, &dst, input.data() + consumed,
                           &src, nullptr);
    if (LZ4F_isError(hint)) {
      d.error = LZ4F_getErrorName(hint);
      break;
    }
    if (dst == 0 && src == 0) break;
    produced += dst;
    consumed += src;
  }
  out->resize(produced);
  d.produced = produced;
  d.whole = d.error.empty() && hint == 0 && consumed == input.size();
  d.too_large = d.error.empty() && consumed < input.size() && produced == capacity;
  return d;
}

// bz2 and roslz4 (ROS1 bag chunks), whose libraries decompress buffer to buffer.
Decompression BufferToBuffer(Codec codec, std::string_view input, uint64_t capacity,
                             std::string* out) {
  Decompression d;
  out->resize(capacity);
  // Their APIs take the input as char*, and only read it.
  char* in = const_cast<char*>(input.data());
  unsigned int size = static_cast<unsigned int>(capacity);
  const unsigned int in_size = static_cast<unsigned int>(input.size());
  if (codec == Codec::kBz2) {
    const int rc = BZ2_bzBuffToBuffDecompress(out->data(), &size, in, in_size, 0, 0);
    d.too_large = rc == BZ_OUTBUFF_FULL;
    if (rc != BZ_OK && rc != BZ_OUTBUFF_FULL) d.error = "bz2 error " + std::to_string(rc);
  } else {
    const int rc = roslz4_buffToBuffDecompress(in, in_size, out->data(), &size);
    d.too_large = rc == ROSLZ4_OUTPUT_SMALL;
    if (rc != ROSLZ4_OK && rc != ROSLZ4_OUTPUT_SMALL) d.error = "lz4 error " + std::to_string(rc);
  }
  d.whole = d.error.empty() && !d.too_large;
  d.produced = d.whole ? size : 0;
  out->resize(d.produced);
  return d;
}

}  // namespace

bool IsZstd(std::string_view bytes) {
  return bytes.size() >= sizeof(kZstdMagic) &&
         std::memcmp(bytes.data(), kZstdMagic, sizeof(kZstdMagic)) == 0;
}

ZstdStream::ZstdStream()
    : stream_(ZSTD_createDStream(), ZSTD_freeDStream), out_(ZSTD_DStreamOutSize()) {
  if (stream_ == nullptr) throw Error("cannot create a zstd decompression stream");
}

namespace {

// One stream's decoding: the input chunks `next` returns through `stream`,
// into the output windows `room` hands out (each filled by `filled`), at
// most `capacity` bytes in all.
template <typename Next, typename Room, typename Filled>
Decompression Decode(ZSTD_DStream* stream, Next&& next, Room&& room, Filled&& filled,
                     uint64_t capacity) {
  ZSTD_DCtx_reset(stream, ZSTD_reset_session_only);
  Decompression d;
  size_t rc = 1;  // 0: the last frame is whole and flushed.
  bool any = false;
  // One call; the bytes it produced, or -1 when decoding must stop (corrupt
  // data, the capacity reached).
  const auto step = [&](ZSTD_inBuffer* in) -> int64_t {
    ZSTD_outBuffer out = room(d.produced);
    const size_t result = ZSTD_decompressStream(stream, &out, in);
    if (ZSTD_isError(result)) {
      d.error = ZSTD_getErrorName(result);
      return -1;
    }
    if (out.pos > capacity - d.produced) {
      d.too_large = true;
      return -1;
    }
    rc = result;
    d.produced += out.pos;
    filled(out);
    if (out.pos == out.size && d.produced == capacity && (in->pos < in->size || rc != 0)) {
      d.too_large = true;  // The room is full and the frame goes on.
      return -1;
    }
    return static_cast<int64_t>(out.pos);
  };
  for (std::string_view chunk; !(chunk = next()).empty();) {
    any = true;
    ZSTD_inBuffer in{chunk.data(), chunk.size(), 0};
    while (in.pos < in.size) {
      if (step(&in) < 0) return d;
    }
  }
  // Output the frame held back for want of room; without input, a frame
  // cut short produces nothing more.
  for (ZSTD_inBuffer none{nullptr, 0, 0}; any && rc != 0;) {
    const int64_t produced = step(&none);
    if (produced < 0) return d;
    if (produced == 0) break;
  }
  d.whole = any && rc == 0;
  return d;
}

}  // namespace

Decompression ZstdStream::Run(const std::function<std::string_view()>& next,
                              const std::function<void(const char*, size_t)>& write,
                              uint64_t capacity) {
  return Decode(
      stream_.get(), next,
      [this](uint64_t) { return ZSTD_outBuffer{out_.data(), out_.size(), 0}; },
      [&](const ZSTD_outBuffer& out) { write(out_.data(), out.pos); }, capacity);
}

Decompression ZstdStream::RunInto(std::string_view input, uint64_t capacity, std::string* out) {
  out->resize(capacity);
  const Decompression d = Decode(
      stream_.get(),
      [&input] {  // All of it at once, then nothing.
        const std::string_view chunk = input;
        input = {};
        return chunk;
      },
      [out, capacity](uint64_t produced) {
        return ZSTD_outBuffer{out->data() + produced, capacity - produced, 0};
      },
      [](const ZSTD_outBuffer&) {}, capacity);
  out->resize(d.produced);
  return d;
}

Decompression DecompressBuffer(Codec codec, std::string_view input, uint64_t capacity,
                               std::string* out) {
  switch (codec) {
    case Codec::kNone: {
      Decompression d;
      d.produced = std::min<uint64_t>(input.size(), capacity);
      out->assign(input.substr(0, d.produced));
      d.whole = true;
      d.too_large = input.size() > capacity;
      return d;
    }
    case Codec::kZstd: {
      ZstdStream stream;
      return stream.RunInto(input, capacity, out);
    }
    case Codec::kLz4Frame:
      return Lz4Frame(input, capacity, out);
    case Codec::kRosLz4:
    case Codec::kBz2:
      return BufferToBuffer(codec, input, capacity, out);
  }
  return {};
}

namespace {

// rosbag2's sentences for what went wrong.
void Check(const Decompression& d, const std::string& where, uint64_t max_bytes) {
  if (!d.error.empty()) throw Error(where + ": corrupt zstd data (" + d.error + ")");
  if (d.too_large) {
    throw Error(where + ": decompresses to more than " + std::to_string(max_bytes) + " bytes");
  }
  if (!d.whole) throw Error(where + ": cut short (its zstd data end inside a frame)");
}

// The chunks of `next`, the first of which must start with the zstd magic.
std::function<std::string_view()> ZstdInput(std::function<std::string_view()> next,
                                            const std::string& where) {
  auto first = std::make_shared<bool>(true);
  return [next = std::move(next), first, where] {
    const std::string_view chunk = next();
    if (*first) {
      if (chunk.empty()) throw Error(where + ": empty, not zstd data");
      if (!IsZstd(chunk)) throw Error(where + ": not zstd data (no zstd magic at its start)");
      *first = false;
    }
    return chunk;
  };
}

}  // namespace

void ZstdDecompressor::DecompressFile(const std::string& path, const std::string& out_path,
                                      const std::string& disk_hint, uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  const std::string unwritable =
      out_path + ": cannot write the decompressed copy of " + path + disk_hint;
  if (!out) throw Error(unwritable);
  std::vector<char> buffer(ZSTD_DStreamInSize());
  const Decompression d = stream_.Run(
      ZstdInput(
          [&] {
            in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
            if (in.bad()) throw Error(path + ": a read error");
            return std::string_view(buffer.data(), static_cast<size_t>(in.gcount()));
          },
          path),
      [&](const char* bytes, size_t size) {
        if (!out.write(bytes, static_cast<std::streamsize>(size))) throw Error(unwritable);
      },
      max_bytes);
  Check(d, path, max_bytes);
  if (!out.flush()) throw Error(unwritable);
}

std::string ZstdDecompressor::Decompress(std::string_view data, const std::string& where,
                                         uint64_t max_bytes) {
  std::string out;
  const Decompression d = stream_.Run(
      ZstdInput(
          [&data] {
            const std::string_view chunk = data;
            data = {};
            return chunk;
          },
          where),
      [&out](const char* bytes, size_t size) { out.append(bytes, size); }, max_bytes);
  Check(d, where, max_bytes);
  return out;
}

}  // namespace eva::internal
