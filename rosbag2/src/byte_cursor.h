#pragma once
// Little-endian fields of an MCAP record, each read checked against the
// record's end. Private to the module.

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include "twintag/common/errors.h"

namespace twintag::rosbag2 {

// What an error names: "<name>[ record][ in the chunk at byte N] at byte M".
// Plain values, so a cursor per message costs no string until it fails.
struct Where {
  static constexpr uint64_t kNotInChunk = ~uint64_t{0};
  const char* name;
  bool record = false;
  uint64_t chunk_at = kNotInChunk;
};

class ByteCursor {
 public:
  // `file` (which must outlive the cursor) and `where` name the place in
  // errors; `base` is the offset of data[0] in the file or its chunk.
  ByteCursor(const uint8_t* data, size_t size, const std::string& file, Where where, uint64_t base)
      : data_(data), size_(size), where_(where), base_(base), file_(&file) {}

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
    std::string where = where_.name;
    if (where_.record) where += " record";
    if (where_.chunk_at != Where::kNotInChunk)
      where += " in the chunk at byte " + std::to_string(where_.chunk_at);
    throw InputError({*file_, 0, ""}, where + " at byte " + std::to_string(base_ + pos_) + ": " + what);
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
  Where where_;
  uint64_t base_;
  const std::string* file_;
};

}  // namespace twintag::rosbag2
