#include "eva/common/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

namespace eva {

MappedFile::MappedFile(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  struct stat status {};
  if (fstat(fd, &status) != 0 || S_ISDIR(status.st_mode)) {
    close(fd);
    return;
  }
  if (S_ISREG(status.st_mode) && status.st_size > 0) {
    const size_t size = static_cast<size_t>(status.st_size);
    void* mapping = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (mapping != MAP_FAILED) {
      // Readers walk recordings front to back: read ahead.
      madvise(mapping, size, MADV_SEQUENTIAL);
      mapping_ = mapping;
      bytes_ = std::string_view(static_cast<const char*>(mapping), size);
      ok_ = true;
    }
  }
  close(fd);
  if (ok_) return;
  std::ifstream in(path, std::ios::binary);
  if (!in) return;
  copy_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  ok_ = !in.bad();
  bytes_ = copy_;
}

MappedFile::~MappedFile() {
  if (mapping_ != nullptr) munmap(mapping_, bytes_.size());
}

}  // namespace eva
