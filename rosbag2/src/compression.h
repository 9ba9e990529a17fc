#pragma once
// Chunk compression as MCAP names it: "" (none), "zstd" (a zstd frame),
// "lz4" (an LZ4 frame, not a raw block). Debian's libzstd and liblz4.

#include <cstdint>
#include <string>
#include <vector>

namespace twintag::rosbag2 {

// Decompresses into *out (exactly `uncompressed_size` bytes) or returns why not.
std::string Decompress(const std::string& compression, const uint8_t* data, size_t size,
                       uint64_t uncompressed_size, std::vector<uint8_t>* out);

// Appends the compressed bytes to *out.
void Compress(const std::string& compression, const uint8_t* data, size_t size, std::vector<uint8_t>* out);

uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size);

}  // namespace twintag::rosbag2
