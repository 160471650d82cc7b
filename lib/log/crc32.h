// CRC-32 (ISO-HDLC, zlib's), internal to the log layer: the checksums MCAP
// files carry over their chunks, data section and summary.
#pragma once

#include <cstdint>
#include <string_view>

namespace eva::internal {

uint32_t Crc32(std::string_view bytes);

}  // namespace eva::internal
