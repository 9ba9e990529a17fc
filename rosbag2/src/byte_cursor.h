#pragma once
// Little-endian fields of an MCAP record, each read checked against the
// record's end. Private to the module.

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>

#include "twintag/common/errors.h"

namespace twintag::rosbag2 {

class ByteCursor {
 public:
  // `where` names the file and record for errors, `base` is the offset of
  // data[0] in the file.
  ByteCursor(const uint8_t* data, size_t size, std::string file, std::string where, uint64_t base)
      : data_(data), size_(size), where_(std::move(where)), base_(base), file_(std::move(file)) {}

  uint8_t U8() { return Fixed<uint8_t>(); }
  uint16_t U16() { return Fixed<uint16_t>(); }
  uint32_t U32() { return Fixed<uint32_t>(); }
  uint64_t U64() { return Fixed<uint64_t>(); }
  std::string String() {
    const uint32_t n = U32();
    Need(n, "string");
    std::string out(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return out;
  }
  // A length-prefixed byte run: a pointer into the record, not a copy.
  const uint8_t* Bytes(uint64_t n, const char* what) {
    Need(n, what);
    const uint8_t* out = data_ + pos_;
    pos_ += n;
    return out;
  }
  std::map<std::string, std::string> StringMap() {
    const uint32_t bytes = U32();
    Need(bytes, "map");
    const size_t end = pos_ + bytes;
    std::map<std::string, std::string> out;
    while (pos_ < end) {
      std::string key = String();
      out[key] = String();
    }
    if (pos_ != end) Fail("a map's entries overrun its length");
    return out;
  }
  size_t pos() const { return pos_; }
  size_t remaining() const { return size_ - pos_; }
  void Skip(uint64_t n) { Bytes(n, "field"); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError({file_, 0, ""}, where_ + " at byte " + std::to_string(base_ + pos_) + ": " + what);
  }

 private:
  template <typename T>
  T Fixed() {
    Need(sizeof(T), "field");
    T out = 0;
    for (size_t i = 0; i < sizeof(T); ++i) out |= static_cast<T>(static_cast<T>(data_[pos_ + i]) << (8 * i));
    pos_ += sizeof(T);
    return out;
  }
  void Need(uint64_t n, const char* what) const {
    if (n > remaining()) {
      Fail(std::string(what) + " of " + std::to_string(n) + " bytes runs past its record (" +
           std::to_string(remaining()) + " bytes left)");
    }
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string where_;
  uint64_t base_;
  std::string file_;
};

}  // namespace twintag::rosbag2
