// MappedFile: a file's bytes, read-only, mapped
// into memory (mmap) rather than copied into it, so that reading a
// recording of many gigabytes (a bag with camera or lidar topics) costs
// the pages the reader touches, which the kernel reclaims at will, not the
// file's size in the process's own memory. A file that cannot be mapped (a
// pipe, a special file) is read into memory instead.
#pragma once

#include <string>
#include <string_view>

namespace eva {

class MappedFile {
 public:
  // Maps the file at `path`; ok() is false when it cannot be opened or read.
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  bool ok() const { return ok_; }
  // The file's bytes, valid as long as this object.
  std::string_view bytes() const { return bytes_; }

 private:
  bool ok_ = false;
  void* mapping_ = nullptr;  // Null when nothing is mapped.
  std::string copy_;         // The bytes of a file that is not mapped.
  std::string_view bytes_;
};

}  // namespace eva
