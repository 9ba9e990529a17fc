// The GIF encoder against an independent LZW decoder written here from the
// GIF89a specification: every pixel must come back as its palette colour.

#include "gif_writer.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace {

struct Decoded {
  int width = 0, height = 0, frames = 0;
  std::vector<uint8_t> palette;
  std::vector<std::vector<uint8_t>> indices;  // Per frame.
};

int Le16(const std::string& s, size_t at) {
  return static_cast<uint8_t>(s[at]) | (static_cast<uint8_t>(s[at + 1]) << 8);
}

std::vector<uint8_t> Lzw(const std::vector<uint8_t>& data, int min_code_size) {
  const int clear = 1 << min_code_size, end = clear + 1;
  std::vector<std::vector<uint8_t>> table;
  const auto reset = [&]() {
    table.clear();
    for (int i = 0; i < clear; ++i) table.push_back({static_cast<uint8_t>(i)});
    table.push_back({});
    table.push_back({});
  };
  reset();
  int width = min_code_size + 1;
  size_t bit = 0;
  std::vector<uint8_t> out, previous;
  bool have_previous = false;
  while (bit + width <= data.size() * 8) {
    int code = 0;
    for (int i = 0; i < width; ++i, ++bit) code |= ((data[bit / 8] >> (bit % 8)) & 1) << i;
    if (code == clear) {
      reset();
      width = min_code_size + 1;
      have_previous = false;
      continue;
    }
    if (code == end) break;
    std::vector<uint8_t> entry;
    if (code < static_cast<int>(table.size())) {
      entry = table[code];
    } else {
      EXPECT_EQ(code, static_cast<int>(table.size())) << "code beyond the table";
      if (!have_previous) return out;
      entry = previous;
      entry.push_back(previous.front());
    }
    out.insert(out.end(), entry.begin(), entry.end());
    if (have_previous && table.size() < 4096) {
      std::vector<uint8_t> added = previous;
      added.push_back(entry.front());
      table.push_back(added);
      if (static_cast<int>(table.size()) == (1 << width) && width < 12) ++width;
    }
    previous = entry;
    have_previous = true;
  }
  return out;
}

Decoded Decode(const std::string& gif) {
  Decoded d;
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  d.width = Le16(gif, 6);
  d.height = Le16(gif, 8);
  const int packed = static_cast<uint8_t>(gif[10]);
  size_t at = 13;
  if (packed & 0x80) {
    const size_t entries = size_t{1} << ((packed & 7) + 1);
    d.palette.assign(gif.begin() + at, gif.begin() + at + 3 * entries);
    at += 3 * entries;
  }
  while (at < gif.size()) {
    const uint8_t block = static_cast<uint8_t>(gif[at++]);
    if (block == 0x3B) break;
    if (block == 0x21) {  // Extension: label, then sub-blocks.
      ++at;
      while (uint8_t n = static_cast<uint8_t>(gif[at++])) at += n;
      continue;
    }
    EXPECT_EQ(block, 0x2C);
    at += 9;
    const int min_code_size = static_cast<uint8_t>(gif[at++]);
    std::vector<uint8_t> data;
    while (uint8_t n = static_cast<uint8_t>(gif[at++])) {
      data.insert(data.end(), gif.begin() + at, gif.begin() + at + n);
      at += n;
    }
    d.indices.push_back(Lzw(data, min_code_size));
    ++d.frames;
  }
  return d;
}

TEST(GifWriter, RoundTripsEveryPixelThroughAnIndependentDecoder) {
  // Odd size; noise (fills and resets the code table many times), flat areas
  // (long runs) and a gradient.
  const int w = 211, h = 157;
  std::mt19937 rng(7);
  std::vector<std::vector<uint8_t>> frames(2, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3));
  for (int f = 0; f < 2; ++f) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        uint8_t* p = &frames[f][(static_cast<size_t>(y) * w + x) * 3];
        for (int c = 0; c < 3; ++c) {
          p[c] = y < h / 3       ? static_cast<uint8_t>(rng())
                 : y < 2 * h / 3 ? static_cast<uint8_t>(200 * f)
                                 : static_cast<uint8_t>((x + c * 40) % 256);
        }
      }
    }
  }
  std::ostringstream out;
  twintag::report::GifWriter writer(out, w, h, 12);
  for (const auto& f : frames) writer.AddFrame(f.data(), w * 3);
  writer.Finish();
  const Decoded d = Decode(out.str());
  ASSERT_EQ(d.width, w);
  ASSERT_EQ(d.height, h);
  ASSERT_EQ(d.frames, 2);
  ASSERT_EQ(d.palette.size(), 768u);
  for (int f = 0; f < 2; ++f) {
    ASSERT_EQ(d.indices[f].size(), static_cast<size_t>(w) * h) << "frame " << f;
    int wrong = 0;
    for (size_t i = 0; i < d.indices[f].size(); ++i) {
      const uint8_t* bgr = &frames[f][i * 3];
      const uint8_t* rgb = &d.palette[d.indices[f][i] * 3];
      // The palette is 6 levels per channel: within half a step (25.5).
      for (int c = 0; c < 3; ++c)
        if (std::abs(static_cast<int>(rgb[c]) - static_cast<int>(bgr[2 - c])) > 26) ++wrong;
    }
    EXPECT_EQ(wrong, 0) << "frame " << f;
  }
}

}  // namespace
