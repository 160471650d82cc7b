#include "zstd_decompression.h"

#include <cstring>
#include <fstream>

#include "eva/common/error.h"

namespace eva::internal {
namespace {

constexpr unsigned char kZstdMagic[4] = {0x28, 0xb5, 0x2f, 0xfd};

}  // namespace

bool IsZstd(std::string_view bytes) {
  return bytes.size() >= sizeof(kZstdMagic) &&
         std::memcmp(bytes.data(), kZstdMagic, sizeof(kZstdMagic)) == 0;
}

ZstdDecompressor::ZstdDecompressor()
    : stream_(ZSTD_createDStream(), ZSTD_freeDStream),
      in_(ZSTD_DStreamInSize()),
      out_(ZSTD_DStreamOutSize()) {
  if (stream_ == nullptr) throw Error("cannot create a zstd decompression stream");
}

template <typename Next, typename Write>
void ZstdDecompressor::Run(Next&& next, Write&& write, const std::string& where,
                           uint64_t max_bytes) {
  ZSTD_DCtx_reset(stream_.get(), ZSTD_reset_session_only);
  uint64_t written = 0;
  const auto step = [&](ZSTD_inBuffer* in) {
    ZSTD_outBuffer out{out_.data(), out_.size(), 0};
    const size_t rc = ZSTD_decompressStream(stream_.get(), &out, in);
    if (ZSTD_isError(rc)) {
      throw Error(where + ": corrupt zstd data (" + ZSTD_getErrorName(rc) + ")");
    }
    if (out.pos > max_bytes - written) {
      throw Error(where + ": decompresses to more than " + std::to_string(max_bytes) + " bytes");
    }
    written += out.pos;
    write(out_.data(), out.pos);
    return std::make_pair(rc, out.pos);
  };
  size_t rc = 0;  // 0: the last frame is whole and flushed.
  bool any = false;
  for (std::string_view chunk; !(chunk = next()).empty();) {
    if (!any && !IsZstd(chunk)) throw Error(where + ": not zstd data (no zstd magic at its start)");
    any = true;
    ZSTD_inBuffer in{chunk.data(), chunk.size(), 0};
    while (in.pos < in.size) rc = step(&in).first;
  }
  if (!any) throw Error(where + ": empty, not zstd data");
  // Output the frame held back for want of room; without input, a frame
  // cut short produces nothing more.
  for (ZSTD_inBuffer none{nullptr, 0, 0}; rc != 0;) {
    const auto [left, produced] = step(&none);
    rc = left;
    if (produced == 0) break;
  }
  if (rc != 0) throw Error(where + ": cut short (its zstd data end inside a frame)");
}

void ZstdDecompressor::DecompressFile(const std::string& path, const std::string& out_path,
                                      const std::string& disk_hint, uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  const std::string unwritable =
      out_path + ": cannot write the decompressed copy of " + path + disk_hint;
  if (!out) throw Error(unwritable);
  Run(
      [&] {
        in.read(in_.data(), static_cast<std::streamsize>(in_.size()));
        if (in.bad()) throw Error(path + ": a read error");
        return std::string_view(in_.data(), static_cast<size_t>(in.gcount()));
      },
      [&](const char* bytes, size_t size) {
        if (!out.write(bytes, static_cast<std::streamsize>(size))) throw Error(unwritable);
      },
      path, max_bytes);
  if (!out.flush()) throw Error(unwritable);
}

std::string ZstdDecompressor::Decompress(std::string_view data, const std::string& where,
                                         uint64_t max_bytes) {
  std::string out;
  Run(
      [&] {  // All of it at once, then nothing.
        const std::string_view chunk = data;
        data = {};
        return chunk;
      },
      [&](const char* bytes, size_t size) { out.append(bytes, size); }, where, max_bytes);
  return out;
}

}  // namespace eva::internal
