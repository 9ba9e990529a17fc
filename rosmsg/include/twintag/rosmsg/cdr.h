#pragma once
// OMG CDR as ROS 2 puts it on the wire and in bags (XCDR1, "plain CDR"): a
// 4-byte encapsulation header (0x00 0x00 big-endian, 0x00 0x01 little-endian,
// two option bytes), then the fields, each primitive aligned to its size
// counted from after the header; strings as a uint32 length that includes the
// terminating NUL; sequences as a uint32 count. Every length is checked
// against the bytes that are left before anything is allocated.

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace twintag::rosmsg {

// A message that does not decode; what() names the field.
class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Endian { kLittle, kBig };

// "CDR_LE", "PL_CDR2_BE", ... for messages; "unknown (0x....)" otherwise.
std::string EncapsulationName(uint16_t id);

class CdrReader {
 public:
  // Throws CdrError for a short buffer or an encapsulation other than
  // XCDR1 (CDR_BE / CDR_LE), naming it.
  CdrReader(const uint8_t* data, size_t size);

  template <typename T>
  void operator()(const char* field, T& value) {
    Scope scope(this, field);
    Read(value);
  }
  Endian endian() const { return endian_; }
  size_t remaining() const { return size_ - pos_; }

 private:
  struct Scope {
    Scope(CdrReader* r, const char* f) : reader(r) { reader->path_.push_back(f); }
    ~Scope() { reader->path_.pop_back(); }
    CdrReader* reader;
  };
  [[noreturn]] void Fail(const std::string& what) const;
  void Align(size_t n);
  void Need(size_t n);

  template <typename T>
  std::enable_if_t<std::is_arithmetic_v<T>> Read(T& value) {
    Align(sizeof(T));
    Need(sizeof(T));
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, data_ + pos_, sizeof(T));
    if (swap_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    std::memcpy(&value, bytes, sizeof(T));
    pos_ += sizeof(T);
  }
  void Read(std::string& value);
  void Read(bool& value) {  // Any byte but 0 is true; a bool never holds another value.
    uint8_t byte = 0;
    Read(byte);
    value = byte != 0;
  }
  template <typename T>
  void Read(std::vector<T>& values) {
    uint32_t count = 0;
    Read(count);
    ReadElements(values, count);
  }
  template <typename T, size_t N>
  void Read(std::array<T, N>& values) {
    for (T& v : values) Read(v);
  }
  template <typename T>
  std::enable_if_t<std::is_class_v<T>> Read(T& message) {
    Serialize(*this, message);  // Found by argument-dependent lookup.
  }

  template <typename T>
  void ReadElements(std::vector<T>& values, uint32_t count) {
    if constexpr (std::is_arithmetic_v<T>) {
      Align(sizeof(T));
      // Checked before the allocation: a lying count is bad input, not 16 GB.
      if (count > remaining() / sizeof(T)) {
        Fail("sequence of " + std::to_string(count) + " elements of " + std::to_string(sizeof(T)) +
             " bytes is longer than the " + std::to_string(remaining()) + " bytes left");
      }
      values.resize(count);
      if (count == 0) return;
      std::memcpy(values.data(), data_ + pos_, count * sizeof(T));
      if (swap_ && sizeof(T) > 1) {
        for (T& v : values) {
          auto* b = reinterpret_cast<uint8_t*>(&v);
          for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        }
      }
      pos_ += count * sizeof(T);
    } else {
      // Every element takes at least one byte (a struct of strings, 4).
      if (count > remaining()) {
        Fail("sequence of " + std::to_string(count) + " elements is longer than the " +
             std::to_string(remaining()) + " bytes left");
      }
      values.clear();
      values.resize(count);
      for (uint32_t i = 0; i < count; ++i) Read(values[i]);
    }
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 4;
  bool swap_ = false;
  Endian endian_ = Endian::kLittle;
  std::vector<const char*> path_;
};

class CdrWriter {
 public:
  explicit CdrWriter(Endian endian = Endian::kLittle);

  template <typename T>
  void operator()(const char* /*field*/, const T& value) {
    Write(value);
  }
  std::vector<uint8_t> Take() { return std::move(out_); }

 private:
  void Align(size_t n);
  template <typename T>
  std::enable_if_t<std::is_arithmetic_v<T>> Write(T value) {
    Align(sizeof(T));
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (swap_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
  }
  void Write(const std::string& value);
  template <typename T>
  void Write(const std::vector<T>& values) {
    Write(static_cast<uint32_t>(values.size()));
    if constexpr (std::is_arithmetic_v<T>) {
      if (values.empty()) return;
      Align(sizeof(T));
      if (!swap_ || sizeof(T) == 1) {
        const auto* b = reinterpret_cast<const uint8_t*>(values.data());
        out_.insert(out_.end(), b, b + values.size() * sizeof(T));
        return;
      }
    }
    for (const T& v : values) Write(v);
  }
  template <typename T, size_t N>
  void Write(const std::array<T, N>& values) {
    for (const T& v : values) Write(v);
  }
  template <typename T>
  std::enable_if_t<std::is_class_v<T>> Write(const T& message) {
    Serialize(*this, const_cast<T&>(message));  // The writer only reads it.
  }

  std::vector<uint8_t> out_;
  bool swap_ = false;
};

}  // namespace twintag::rosmsg
