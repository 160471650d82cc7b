#include "temporary_file.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "eva/common/error.h"

namespace eva::internal {

namespace fs = std::filesystem;

TemporaryFile::TemporaryFile(const std::string& prefix, const std::string& owner,
                             const std::string& what) {
  std::error_code error;
  const fs::path folder = fs::temp_directory_path(error);
  std::string name = (folder / (prefix + "-XXXXXX")).string();
  const int fd = error ? -1 : mkstemp(name.data());
  if (fd < 0) {
    // temp_directory_path fails on a TMPDIR that is not a folder: name it.
    const char* tmpdir = std::getenv("TMPDIR");
    throw Error(owner + ": cannot create a temporary file for " + what + " in '" +
                (error ? std::string(tmpdir != nullptr ? tmpdir : "") : folder.string()) +
                "' (TMPDIR sets where it is written)");
  }
  close(fd);
  path_ = name;
}

TemporaryFile::~TemporaryFile() {
  std::error_code ignored;  // A destructor never throws.
  fs::remove(path_, ignored);
}

}  // namespace eva::internal
