// Shared by the fuzz targets: eva's parsers read files, so each input is
// written to a scratch file first. An eva::Error is the expected answer to
// a malformed input; anything else (a crash, a sanitizer report, another
// exception escaping) is a bug the fuzzer reports.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "eva/common/error.h"

namespace eva::fuzz {

// A file of this process in the temporary folder, ending in `suffix`.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& suffix) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string path =
      std::string(tmp != nullptr ? tmp : "/tmp") + "/eva_fuzz_" + std::to_string(getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `parse(path)` on the input written as a file, eva::Error allowed.
template <typename Parse>
int ParseFile(const uint8_t* data, size_t size, const std::string& suffix, Parse parse) {
  const std::string path = WriteInput(data, size, suffix);
  try {
    parse(path);
  } catch (const Error&) {
  }
  std::remove(path.c_str());
  return 0;
}

}  // namespace eva::fuzz
