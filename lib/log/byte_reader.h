// A bounds-checked little-endian reader over bytes, internal to the log
// layer: the binary formats (ULog, MCAP, ROS1 bags, CDR) read through it,
// so that a length or an offset that points past the data is an eva::Error
// naming the file and what was being read, never a read out of bounds.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "eva/common/error.h"

namespace eva::internal {

// The little-endian value at `at` of `bytes`, which must hold it (else an
// eva::Error naming `what`). Little-endian hosts (x86-64, arm64) only.
template <typename T>
T LittleEndianAt(std::string_view bytes, size_t at, const char* what = "data") {
  if (at > bytes.size() || sizeof(T) > bytes.size() - at) {
    throw Error(std::string(what) + ": a field past its end (at byte " + std::to_string(at) +
                " of " + std::to_string(bytes.size()) + ")");
  }
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

class ByteReader {
 public:
  // `what` names the data in messages ("file.mcap: chunk at byte 1234").
  ByteReader(const uint8_t* data, size_t size, std::string what)
      : data_(data), size_(size), what_(std::move(what)) {}
  ByteReader(std::string_view bytes, std::string what)
      : ByteReader(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), std::move(what)) {}

  size_t position() const { return position_; }
  size_t size() const { return size_; }
  size_t left() const { return size_ - position_; }
  bool done() const { return position_ >= size_; }
  const uint8_t* data() const { return data_; }
  const std::string& what() const { return what_; }

  void Seek(size_t position) {
    if (position > size_) Fail("an offset beyond its end");
    position_ = position;
  }
  void Skip(size_t n) { Seek(Need(n) + n); }

  template <typename T>
  T Read() {
    T value;
    std::memcpy(&value, data_ + Need(sizeof(T)), sizeof(T));
    position_ += sizeof(T);
    return value;  // Little-endian hosts (x86-64, arm64) only.
  }
  // The value at `position`, without moving (its bytes must lie within).
  template <typename T>
  T ReadAt(size_t position) const {
    if (position > size_ || sizeof(T) > size_ - position) Fail("a field past its end");
    return LittleEndianAt<T>(std::string_view(reinterpret_cast<const char*>(data_), size_),
                             position);
  }
  uint8_t U8() { return Read<uint8_t>(); }
  uint16_t U16() { return Read<uint16_t>(); }
  uint32_t U32() { return Read<uint32_t>(); }
  uint64_t U64() { return Read<uint64_t>(); }
  double F64() { return Read<double>(); }

  // The next n bytes, as a view into the data.
  std::string_view Bytes(uint64_t n) {
    if (n > left()) Fail("a length of " + std::to_string(n) + " bytes past its end");
    const std::string_view v(reinterpret_cast<const char*>(data_ + position_),
                             static_cast<size_t>(n));
    position_ += static_cast<size_t>(n);
    return v;
  }

  [[noreturn]] void Fail(const std::string& problem) const {
    throw Error(what_ + ": " + problem + " (at byte " + std::to_string(position_) + " of " +
                std::to_string(size_) + ")");
  }

 private:
  size_t Need(size_t n) const {
    if (n > left()) Fail("truncated: it ends before its fields do");
    return position_;
  }

  const uint8_t* data_;
  size_t size_;
  std::string what_;
  size_t position_ = 0;
};

}  // namespace eva::internal
