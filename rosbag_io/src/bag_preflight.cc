#include "bag_preflight.h"

#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "twintag/common/errors.h"

namespace twintag::rosbag_io {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicLength = sizeof(kMagic) - 1;
constexpr uint8_t kOpFileHeader = 0x03;
constexpr uint8_t kOpChunk = 0x05;
// A record header is a handful of short fields.
constexpr uint32_t kMaxHeaderBytes = 1 << 20;

uint32_t U32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24); }
uint64_t U64(const uint8_t* p) { return U32(p) | (uint64_t{U32(p + 4)} << 32); }

// name -> value of a record header (`len name=value` fields).
std::map<std::string, std::string> Fields(const std::vector<uint8_t>& header) {
  std::map<std::string, std::string> out;
  for (size_t i = 0; i + 4 <= header.size();) {
    const uint32_t length = U32(&header[i]);
    i += 4;
    if (length > header.size() - i) break;
    const std::string field(reinterpret_cast<const char*>(&header[i]), length);
    const size_t eq = field.find('=');
    if (eq != std::string::npos) out[field.substr(0, eq)] = field.substr(eq + 1);
    i += length;
  }
  return out;
}

}  // namespace

void CheckBagRecordLengths(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError({path, 0, ""}, "cannot open file");
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  char magic[kMagicLength] = {};
  in.read(magic, kMagicLength);
  if (!in || std::memcmp(magic, kMagic, kMagicLength) != 0) {
    throw InputError({path, 0, ""}, "not a ROS 1 bag (no '#ROSBAG V2.0' at the start)");
  }
  uint64_t offset = kMagicLength;
  const auto fail = [&](const std::string& what) {
    throw InputError({path, 0, ""}, "damaged bag: record at byte " + std::to_string(offset) + ": " + what);
  };
  while (offset < file_size) {
    uint8_t length_bytes[4];
    if (file_size - offset < 4) fail("truncated (a `rosbag reindex` may recover it)");
    in.seekg(static_cast<std::streamoff>(offset));
    in.read(reinterpret_cast<char*>(length_bytes), 4);
    const uint32_t header_length = U32(length_bytes);
    if (header_length > kMaxHeaderBytes || header_length > file_size - offset - 4) {
      fail("header of " + std::to_string(header_length) + " bytes runs past the end of the file");
    }
    std::vector<uint8_t> header(header_length);
    in.read(reinterpret_cast<char*>(header.data()), header_length);
    if (file_size - offset - 4 - header_length < 4) fail("truncated after its header");
    in.read(reinterpret_cast<char*>(length_bytes), 4);
    const uint32_t data_length = U32(length_bytes);
    if (data_length > file_size - offset - 8 - header_length) {
      fail("data of " + std::to_string(data_length) + " bytes runs past the end of the file");
    }
    const auto fields = Fields(header);
    const auto op = fields.find("op");
    const uint8_t code = op != fields.end() && op->second.size() == 1 ? static_cast<uint8_t>(op->second[0]) : 0;
    if (code == kOpFileHeader) {
      const auto index = fields.find("index_pos");
      if (index != fields.end() && index->second.size() == 8) {
        const uint64_t index_pos = U64(reinterpret_cast<const uint8_t*>(index->second.data()));
        if (index_pos > file_size) {
          fail("the index position " + std::to_string(index_pos) + " lies past the end of the file (" +
               std::to_string(file_size) + " bytes): truncated? `rosbag reindex` may recover it");
        }
      }
    } else if (code == kOpChunk) {
      const auto size = fields.find("size");
      if (size != fields.end() && size->second.size() == 4 &&
          U32(reinterpret_cast<const uint8_t*>(size->second.data())) > kMaxChunkBytes) {
        fail("a chunk declaring more than " + std::to_string(kMaxChunkBytes >> 20) + " MiB uncompressed");
      }
    }
    offset += 8 + uint64_t{header_length} + data_length;
  }
}

}  // namespace twintag::rosbag_io
