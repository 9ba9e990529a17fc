#include "bag_preflight.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include "twintag/common/errors.h"

namespace twintag::rosbag_io {

namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicLength = sizeof(kMagic) - 1;
enum Op : uint8_t {
  kMessageData = 0x02,
  kFileHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};
// A record header is a handful of short fields.
constexpr uint32_t kMaxHeaderBytes = 1 << 20;

uint32_t U32(const uint8_t* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24); }
uint64_t U64(const uint8_t* p) { return U32(p) | (uint64_t{U32(p + 4)} << 32); }

struct Damaged {
  std::string what;
};

// name -> value of a `len name=value ...` block, as ros::Header::parse reads
// it; refused where a field would run past the block (the parser of Debian's
// cpp_common does not check) or has no '='.
std::map<std::string, std::string> Fields(const uint8_t* data, size_t size) {
  std::map<std::string, std::string> out;
  for (size_t i = 0; i < size;) {
    if (size - i < 4) throw Damaged{"a header field's length is cut off"};
    const uint32_t length = U32(data + i);
    i += 4;
    if (length == 0 || length > size - i) throw Damaged{"a header field runs past its header"};
    const char* field = reinterpret_cast<const char*>(data + i);
    const char* eq = static_cast<const char*>(std::memchr(field, '=', length));
    if (eq == nullptr) throw Damaged{"a header field without '='"};
    out[std::string(field, eq)] = std::string(eq + 1, field + length);
    i += length;
  }
  return out;
}

uint8_t OpOf(const std::map<std::string, std::string>& fields) {
  const auto op = fields.find("op");
  if (op == fields.end() || op->second.size() != 1) throw Damaged{"a record without an op code"};
  return static_cast<uint8_t>(op->second[0]);
}

const std::string& Field(const std::map<std::string, std::string>& fields, const char* name, size_t size) {
  const auto f = fields.find(name);
  if (f == fields.end() || f->second.size() != size) {
    throw Damaged{std::string("field '") + name + "' is missing or not " + std::to_string(size) + " bytes"};
  }
  return f->second;
}

uint32_t FieldU32(const std::map<std::string, std::string>& fields, const char* name) {
  return U32(reinterpret_cast<const uint8_t*>(Field(fields, name, 4).data()));
}
uint64_t FieldU64(const std::map<std::string, std::string>& fields, const char* name) {
  return U64(reinterpret_cast<const uint8_t*>(Field(fields, name, 8).data()));
}

// Bytes of a chunk's (uncompressed) data: in memory after decompression, or
// read from the file for an uncompressed chunk (raw images: hundreds of MB
// that need not be read twice).
class ChunkBytes {
 public:
  explicit ChunkBytes(std::vector<uint8_t> data) : data_(std::move(data)), size_(data_.size()) {}
  ChunkBytes(std::ifstream* file, uint64_t offset, uint64_t size)
      : file_(file), offset_(offset), size_(size) {}
  uint64_t size() const { return size_; }
  std::vector<uint8_t> Read(uint64_t at, uint64_t length) const {
    if (file_ == nullptr) return std::vector<uint8_t>(data_.begin() + at, data_.begin() + at + length);
    std::vector<uint8_t> out(length);
    file_->seekg(static_cast<std::streamoff>(offset_ + at));
    file_->read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(length));
    if (!*file_) throw Damaged{"cannot read a chunk"};
    return out;
  }

 private:
  std::vector<uint8_t> data_;
  std::ifstream* file_ = nullptr;
  uint64_t offset_ = 0;
  uint64_t size_ = 0;
};

// The records inside a chunk: message data and connection records. Returns
// the offset of each, for the index data.
std::set<uint32_t> CheckChunkRecords(const ChunkBytes& chunk) {
  std::set<uint32_t> starts;
  const uint64_t size = chunk.size();
  for (uint64_t i = 0; i < size;) {
    starts.insert(static_cast<uint32_t>(i));
    if (size - i < 4) throw Damaged{"a record inside a chunk is cut off"};
    const uint32_t header_length = U32(chunk.Read(i, 4).data());
    if (header_length > kMaxHeaderBytes || header_length > size - i - 4) {
      throw Damaged{"a record header runs past its chunk"};
    }
    const std::vector<uint8_t> header = chunk.Read(i + 4, header_length);
    const auto fields = Fields(header.data(), header.size());
    const uint64_t data_at = i + 4 + header_length;
    if (size - data_at < 4) throw Damaged{"a record inside a chunk is cut off after its header"};
    const uint32_t data_length = U32(chunk.Read(data_at, 4).data());
    if (data_length > size - data_at - 4) throw Damaged{"a record's data runs past its chunk"};
    const uint8_t op = OpOf(fields);
    if (op == kConnection) {
      const std::vector<uint8_t> connection = chunk.Read(data_at + 4, data_length);
      Fields(connection.data(), connection.size());  // The connection header.
      FieldU32(fields, "conn");
    } else if (op == kMessageData) {
      FieldU32(fields, "conn");
      FieldU64(fields, "time");
    } else {
      throw Damaged{"a record of op " + std::to_string(op) + " inside a chunk"};
    }
    i = data_at + 4 + data_length;
  }
  return starts;
}

std::vector<uint8_t> Decompress(const std::string& compression, std::vector<uint8_t> data, uint32_t size) {
  std::vector<uint8_t> out(size);
  unsigned int out_size = size;
  if (compression == "bz2") {
    const int status = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_size,
                                                  reinterpret_cast<char*>(data.data()),
                                                  static_cast<unsigned int>(data.size()), 0, 0);
    if (status != BZ_OK)
      throw Damaged{"a bz2 chunk does not decompress (bzip2 status " + std::to_string(status) + ")"};
  } else if (compression == "lz4") {
    const int status = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(data.data()),
                                                   static_cast<unsigned int>(data.size()),
                                                   reinterpret_cast<char*>(out.data()), &out_size);
    if (status != 0) throw Damaged{"an lz4 chunk does not decompress"};
  } else {
    throw Damaged{"unknown chunk compression '" + compression + "'"};
  }
  if (out_size != size) throw Damaged{"a chunk decompresses to another size than it declares"};
  return out;
}

class Walker {
 public:
  Walker(const std::string& path) : path_(path), in_(path, std::ios::binary | std::ios::ate) {
    if (!in_) throw InputError({path, 0, ""}, "cannot open file");
    size_ = static_cast<uint64_t>(in_.tellg());
  }

  void Run() {
    in_.seekg(0);
    char magic[kMagicLength] = {};
    in_.read(magic, kMagicLength);
    if (!in_ || std::memcmp(magic, kMagic, kMagicLength) != 0) {
      throw InputError({path_, 0, ""}, "not a ROS 1 bag (no '#ROSBAG V2.0' at the start)");
    }
    uint64_t offset = kMagicLength;
    try {
      while (offset < size_) offset = Record(offset);
      CheckReferences();
    } catch (const Damaged& d) {
      throw InputError({path_, 0, ""}, "damaged bag: record at byte " + std::to_string(offset) + ": " +
                                           d.what + " (`rosbag check` / `rosbag reindex` may tell more)");
    }
  }

 private:
  std::vector<uint8_t> Read(uint64_t at, uint64_t length) {
    std::vector<uint8_t> out(length);
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(length));
    if (!in_) throw Damaged{"cannot read " + std::to_string(length) + " bytes"};
    return out;
  }

  // One top-level record; returns the offset of the next.
  uint64_t Record(uint64_t offset) {
    starts_.insert(offset);
    if (size_ - offset < 4) throw Damaged{"truncated"};
    const uint32_t header_length = U32(Read(offset, 4).data());
    if (header_length > kMaxHeaderBytes || header_length > size_ - offset - 4) {
      throw Damaged{"a header of " + std::to_string(header_length) + " bytes runs past the end of the file"};
    }
    const std::vector<uint8_t> header = Read(offset + 4, header_length);
    const auto fields = Fields(header.data(), header.size());
    const uint64_t data_at = offset + 4 + header_length;
    if (size_ - data_at < 4) throw Damaged{"truncated after its header"};
    const uint32_t data_length = U32(Read(data_at, 4).data());
    if (data_length > size_ - data_at - 4) {
      throw Damaged{"data of " + std::to_string(data_length) + " bytes runs past the end of the file"};
    }
    const uint64_t data = data_at + 4;
    switch (OpOf(fields)) {
      case kFileHeader:
        index_pos_ = FieldU64(fields, "index_pos");
        FieldU32(fields, "conn_count");
        FieldU32(fields, "chunk_count");
        break;
      case kChunk: {
        const uint32_t size = FieldU32(fields, "size");
        if (size > kMaxChunkBytes) throw Damaged{"a chunk declaring more than 1 GiB uncompressed"};
        const auto compression = fields.find("compression");
        if (compression == fields.end()) throw Damaged{"a chunk without a compression field"};
        if (compression->second == "none") {
          if (size != data_length)
            throw Damaged{"an uncompressed chunk whose size field disagrees with its data"};
          last_chunk_records_ = CheckChunkRecords(ChunkBytes(&in_, data, data_length));
        } else {
          last_chunk_records_ =
              CheckChunkRecords(ChunkBytes(Decompress(compression->second, Read(data, data_length), size)));
        }
        chunks_.insert(offset);
        break;
      }
      case kIndexData: {
        if (FieldU32(fields, "ver") != 1) throw Damaged{"index data of an unknown version"};
        FieldU32(fields, "conn");
        const uint32_t count = FieldU32(fields, "count");
        if (uint64_t{count} * 12 != data_length)
          throw Damaged{"index data whose count disagrees with its size"};
        const std::vector<uint8_t> entries = Read(data, data_length);
        for (uint32_t k = 0; k < count; ++k) {
          if (last_chunk_records_.count(U32(&entries[12 * k + 8])) == 0) {
            throw Damaged{"index data pointing between the records of its chunk"};
          }
        }
        break;
      }
      case kConnection: {
        FieldU32(fields, "conn");
        const std::vector<uint8_t> connection = Read(data, data_length);
        Fields(connection.data(), connection.size());
        break;
      }
      case kChunkInfo: {
        if (FieldU32(fields, "ver") != 1) throw Damaged{"chunk info of an unknown version"};
        chunk_refs_.push_back(FieldU64(fields, "chunk_pos"));
        FieldU64(fields, "start_time");
        FieldU64(fields, "end_time");
        const uint32_t count = FieldU32(fields, "count");
        if (uint64_t{count} * 8 != data_length)
          throw Damaged{"chunk info whose count disagrees with its size"};
        break;
      }
      default:
        throw Damaged{"a top-level record of an unknown op"};
    }
    return data + data_length;
  }

  // Where the file header and the chunk infos point must be records.
  void CheckReferences() const {
    if (index_pos_ != 0 && starts_.count(index_pos_) == 0) {
      throw Damaged{"the file header's index position " + std::to_string(index_pos_) +
                    " is not a record (truncated?)"};
    }
    for (uint64_t pos : chunk_refs_) {
      if (chunks_.count(pos) == 0)
        throw Damaged{"a chunk info pointing at byte " + std::to_string(pos) + ", not a chunk"};
    }
  }

  std::string path_;
  std::ifstream in_;
  uint64_t size_ = 0;
  uint64_t index_pos_ = 0;
  std::set<uint64_t> starts_, chunks_;
  std::vector<uint64_t> chunk_refs_;
  std::set<uint32_t> last_chunk_records_;
};

}  // namespace

void CheckBagRecordLengths(const std::string& path) { Walker(path).Run(); }

}  // namespace twintag::rosbag_io
