#include "twintag/rosmsg/cdr.h"

#include <cstdio>

namespace twintag::rosmsg {

namespace {

constexpr uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001;

bool HostIsLittle() {
  const uint16_t one = 1;
  uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::string EncapsulationName(uint16_t id) {
  switch (id) {
    case 0x0000:
      return "CDR_BE";
    case 0x0001:
      return "CDR_LE";
    case 0x0002:
      return "PL_CDR_BE";
    case 0x0003:
      return "PL_CDR_LE";
    case 0x0006:
      return "CDR2_BE";
    case 0x0007:
      return "CDR2_LE";
    case 0x0008:
      return "D_CDR2_BE";
    case 0x0009:
      return "D_CDR2_LE";
    case 0x000a:
      return "PL_CDR2_BE";
    case 0x000b:
      return "PL_CDR2_LE";
    default: {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "unknown (0x%04x)", id);
      return buffer;
    }
  }
}

CdrReader::CdrReader(const uint8_t* data, size_t size) : data_(data), size_(size) {
  if (size < 4)
    throw CdrError("message of " + std::to_string(size) + " bytes has no CDR encapsulation header");
  const uint16_t id = static_cast<uint16_t>((data[0] << 8) | data[1]);
  if (id != kCdrBe && id != kCdrLe) {
    throw CdrError("encapsulation " + EncapsulationName(id) +
                   " is not supported (XCDR1 CDR_LE or CDR_BE, as ROS 2's rmw writes)");
  }
  endian_ = id == kCdrLe ? Endian::kLittle : Endian::kBig;
  swap_ = (endian_ == Endian::kLittle) != HostIsLittle();
}

void CdrReader::Fail(const std::string& what) const {
  std::string field;
  for (const char* f : path_) {
    if (*f == '\0') continue;
    field += (field.empty() ? "" : ".") + std::string(f);
  }
  throw CdrError("field " + (field.empty() ? std::string("(message)") : field) + " at byte " +
                 std::to_string(pos_) + " of " + std::to_string(size_) + ": " + what);
}

void CdrReader::Align(size_t n) {
  const size_t offset = (pos_ - 4) % n;
  if (offset == 0) return;
  const size_t pad = n - offset;
  Need(pad);
  pos_ += pad;
}

void CdrReader::Need(size_t n) {
  if (n > remaining())
    Fail("needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left");
}

void CdrReader::Read(std::string& value) {
  uint32_t length = 0;
  Read(length);
  if (length > remaining()) {
    Fail("string of " + std::to_string(length) + " bytes is longer than the " + std::to_string(remaining()) +
         " bytes left");
  }
  if (length == 0) {  // Some writers send an empty string without its NUL.
    value.clear();
    return;
  }
  if (data_[pos_ + length - 1] != '\0') Fail("string is not NUL-terminated");
  value.assign(reinterpret_cast<const char*>(data_ + pos_), length - 1);
  pos_ += length;
}

CdrWriter::CdrWriter(Endian endian) {
  swap_ = (endian == Endian::kLittle) != HostIsLittle();
  out_ = {0x00, static_cast<uint8_t>(endian == Endian::kLittle ? kCdrLe : kCdrBe), 0x00, 0x00};
  out_.reserve(256);
}

void CdrWriter::Align(size_t n) {
  const size_t offset = (out_.size() - 4) % n;
  if (offset != 0) out_.insert(out_.end(), n - offset, 0);
}

void CdrWriter::Write(const std::string& value) {
  Write(static_cast<uint32_t>(value.size() + 1));
  out_.insert(out_.end(), value.begin(), value.end());
  out_.push_back(0);
}

}  // namespace twintag::rosmsg
