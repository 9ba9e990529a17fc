#include "compression.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <stdexcept>

namespace twintag::rosbag2 {

namespace {
constexpr int kZstdLevel = 1;  // rosbag2's "zstd_fast": speed first, as a recorder needs.
}

std::string Decompress(const std::string& compression, const uint8_t* data, size_t size,
                       uint64_t uncompressed_size, std::vector<uint8_t>* out) {
  out->resize(uncompressed_size);
  if (compression.empty()) {
    if (size != uncompressed_size) {
      return "an uncompressed chunk of " + std::to_string(size) + " bytes declares " +
             std::to_string(uncompressed_size);
    }
    std::copy(data, data + size, out->begin());
    return "";
  }
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out->data(), out->size(), data, size);
    if (ZSTD_isError(n)) return std::string("zstd: ") + ZSTD_getErrorName(n);
    if (n != uncompressed_size) {
      return "zstd gave " + std::to_string(n) + " bytes, the chunk declares " +
             std::to_string(uncompressed_size);
    }
    return "";
  }
  if (compression == "lz4") {
    LZ4F_dctx* context = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) return "lz4: no context";
    size_t in_pos = 0, out_pos = 0;
    std::string why;
    while (in_pos < size) {
      size_t in_left = size - in_pos, out_left = out->size() - out_pos;
      const size_t hint =
          LZ4F_decompress(context, out->data() + out_pos, &out_left, data + in_pos, &in_left, nullptr);
      if (LZ4F_isError(hint)) {
        why = std::string("lz4: ") + LZ4F_getErrorName(hint);
        break;
      }
      in_pos += in_left;
      out_pos += out_left;
      if (hint == 0) break;  // End of frame.
      if (in_left == 0 && out_left == 0) {
        why = "lz4: the frame is longer than the chunk declares";
        break;
      }
    }
    LZ4F_freeDecompressionContext(context);
    if (!why.empty()) return why;
    if (out_pos != uncompressed_size) {
      return "lz4 gave " + std::to_string(out_pos) + " bytes, the chunk declares " +
             std::to_string(uncompressed_size);
    }
    return "";
  }
  return "unknown compression '" + compression + "' (supported: none, zstd, lz4)";
}

void Compress(const std::string& compression, const uint8_t* data, size_t size, std::vector<uint8_t>* out) {
  const size_t start = out->size();
  if (compression.empty()) {
    out->insert(out->end(), data, data + size);
  } else if (compression == "zstd") {
    out->resize(start + ZSTD_compressBound(size));
    const size_t n = ZSTD_compress(out->data() + start, out->size() - start, data, size, kZstdLevel);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out->resize(start + n);
  } else if (compression == "lz4") {
    LZ4F_preferences_t preferences{};
    preferences.frameInfo.contentSize = size;
    out->resize(start + LZ4F_compressFrameBound(size, &preferences));
    const size_t n = LZ4F_compressFrame(out->data() + start, out->size() - start, data, size, &preferences);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out->resize(start + n);
  } else {
    throw std::runtime_error("unknown compression " + compression);
  }
}

uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size) {
  while (size > 0) {  // zlib takes a uInt length.
    const uInt n = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = static_cast<uint32_t>(crc32(crc, data, n));
    data += n;
    size -= n;
  }
  return crc;
}

}  // namespace twintag::rosbag2
