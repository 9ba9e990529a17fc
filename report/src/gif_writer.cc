#include "gif_writer.h"

#include <unordered_map>

namespace twintag::report {

namespace {

constexpr int kLevels = 6;  // Per channel: 6 x 6 x 6 = 216 palette entries.

void Put16(std::ostream& out, int v) {
  out.put(static_cast<char>(v & 0xff));
  out.put(static_cast<char>((v >> 8) & 0xff));
}

int Level(uint8_t v) { return (v * (kLevels - 1) + 127) / 255; }

// Variable-width LZW codes packed little-endian into 255-byte sub-blocks.
class BitPacker {
 public:
  explicit BitPacker(std::ostream& out) : out_(out) {}
  void Write(int code, int width) {
    bits_ |= static_cast<uint32_t>(code) << count_;
    count_ += width;
    while (count_ >= 8) {
      Byte(static_cast<uint8_t>(bits_ & 0xff));
      bits_ >>= 8;
      count_ -= 8;
    }
  }
  void Flush() {
    if (count_ > 0) Byte(static_cast<uint8_t>(bits_ & 0xff));
    bits_ = 0;
    count_ = 0;
    if (!block_.empty()) EmitBlock();
    out_.put(0);
  }

 private:
  void Byte(uint8_t b) {
    block_.push_back(b);
    if (block_.size() == 255) EmitBlock();
  }
  void EmitBlock() {
    out_.put(static_cast<char>(block_.size()));
    out_.write(reinterpret_cast<const char*>(block_.data()), static_cast<std::streamsize>(block_.size()));
    block_.clear();
  }
  std::ostream& out_;
  uint32_t bits_ = 0;
  int count_ = 0;
  std::vector<uint8_t> block_;
};

}  // namespace

GifWriter::GifWriter(std::ostream& out, int width, int height, int delay_centiseconds)
    : out_(out), width_(width), height_(height), delay_cs_(delay_centiseconds) {
  out_.write("GIF89a", 6);
  Put16(out_, width_);
  Put16(out_, height_);
  out_.put(static_cast<char>(0xF7));  // Global table of 256 entries, 8 bits per channel.
  out_.put(0);
  out_.put(0);
  for (int i = 0; i < 256; ++i) {
    const int r = i / 36, g = (i / 6) % 6, b = i % 6;
    const bool used = i < kLevels * kLevels * kLevels;
    out_.put(static_cast<char>(used ? r * 51 : 0));
    out_.put(static_cast<char>(used ? g * 51 : 0));
    out_.put(static_cast<char>(used ? b * 51 : 0));
  }
  // Loop forever (NETSCAPE2.0 application extension).
  const char loop[] = {'\x21', '\xFF', '\x0B', 'N', 'E',    'T',    'S',    'C',    'A',   'P',
                       'E',    '2',    '.',    '0', '\x03', '\x01', '\x00', '\x00', '\x00'};
  out_.write(loop, sizeof(loop));
}

void GifWriter::AddFrame(const uint8_t* bgr, int stride_bytes) {
  out_.put(0x21);
  out_.put(static_cast<char>(0xF9));
  out_.put(4);
  out_.put(0);
  Put16(out_, delay_cs_);
  out_.put(0);
  out_.put(0);
  out_.put(0x2C);
  Put16(out_, 0);
  Put16(out_, 0);
  Put16(out_, width_);
  Put16(out_, height_);
  out_.put(0);
  constexpr int kMinCodeSize = 8, kClear = 256, kEnd = 257;
  out_.put(kMinCodeSize);
  BitPacker packer(out_);
  std::unordered_map<uint32_t, int> table;
  table.reserve(8192);
  int next_code = kEnd + 1, width = kMinCodeSize + 1;
  packer.Write(kClear, width);
  int prefix = -1;
  for (int y = 0; y < height_; ++y) {
    const uint8_t* row = bgr + static_cast<size_t>(y) * stride_bytes;
    for (int x = 0; x < width_; ++x) {
      const int index = Level(row[3 * x + 2]) * 36 + Level(row[3 * x + 1]) * 6 + Level(row[3 * x]);
      if (prefix < 0) {
        prefix = index;
        continue;
      }
      const uint32_t key = (static_cast<uint32_t>(prefix) << 8) | static_cast<uint32_t>(index);
      const auto it = table.find(key);
      if (it != table.end()) {
        prefix = it->second;
        continue;
      }
      packer.Write(prefix, width);
      table.emplace(key, next_code);
      // The decoder adds each entry one code later than we do: widen when the
      // next entry no longer fits, and start over when the table is full.
      if (next_code == (1 << width) && width < 12) ++width;
      if (++next_code == 4096) {
        packer.Write(kClear, width);
        table.clear();
        next_code = kEnd + 1;
        width = kMinCodeSize + 1;
      }
      prefix = index;
    }
  }
  if (prefix >= 0) packer.Write(prefix, width);
  packer.Write(kEnd, width);
  packer.Flush();
}

void GifWriter::Finish() { out_.put(0x3B); }

}  // namespace twintag::report
