// TemporaryFile, internal to the log layer: a file of eva's own in TMPDIR
// (std::filesystem::temp_directory_path), for the copies eva writes to read
// a user's file (a ROS1 bag with its index rebuilt, a ROS 2 bag file
// decompressed): never beside the user's file, and removed with this
// object, on the error paths too.
#pragma once

#include <string>

namespace eva::internal {

class TemporaryFile {
 public:
  // Creates an empty file named "<prefix>-XXXXXX". Throws eva::Error
  // "<owner>: cannot create a temporary file for <what> in '<folder>'
  // (TMPDIR sets where it is written)" when it cannot.
  TemporaryFile(const std::string& prefix, const std::string& owner, const std::string& what);
  // Removes the file; never throws.
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace eva::internal
