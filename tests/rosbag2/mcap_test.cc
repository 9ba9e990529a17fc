// The MCAP reader and writer against each other and against damage: every
// compression, chunked or not, with or without a summary, cut short, CRCs.

#include "twintag/rosbag2/mcap.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::rosbag2 {
namespace {

namespace fs = std::filesystem;
using twintag::testing::TempDir;

constexpr int kMessages = 3000;  // Several 4 KiB chunks.

std::vector<uint8_t> Payload(int i) {
  std::vector<uint8_t> p(40 + i % 17);
  for (size_t k = 0; k < p.size(); ++k) p[k] = static_cast<uint8_t>(i * 31 + k);
  return p;
}

void WriteSample(const std::string& path, McapCompression compression, bool chunked) {
  McapWriterOptions options;
  options.compression = compression;
  options.chunked = chunked;
  options.chunk_size = 4096;
  McapWriter writer(path, options);
  const uint16_t schema = writer.AddSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  const uint16_t a = writer.AddChannel(schema, "/a", "cdr", {{"offered_qos_profiles", "- {}"}});
  const uint16_t b = writer.AddChannel(schema, "/b", "cdr", {});
  for (int i = 0; i < kMessages; ++i) {
    const auto p = Payload(i);
    writer.Write(i % 3 == 0 ? b : a, 1000 + i, 1000 + i, p.data(), p.size());
  }
  writer.Close();
}

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void WriteFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// The file offsets of the data section's top-level records with `op`.
std::vector<size_t> RecordsWithOp(const std::vector<uint8_t>& bytes, uint8_t op) {
  std::vector<size_t> out;
  for (size_t at = 8; at + 9 <= bytes.size();) {
    uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= uint64_t{bytes[at + 1 + i]} << (8 * i);
    if (bytes[at] == op) out.push_back(at);
    if (bytes[at] == 0x0F) break;  // DataEnd
    at += 9 + length;
  }
  return out;
}

std::string ErrorOf(const std::string& path) {
  try {
    McapReader reader(path);
    reader.ForEach([](const McapMessage&) {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Mcap, EveryCompressionChunkedOrNotReadsBackEveryMessage) {
  TempDir dir;
  std::map<std::string, uintmax_t> sizes;
  for (McapCompression c : {McapCompression::kNone, McapCompression::kZstd, McapCompression::kLz4}) {
    for (bool chunked : {true, false}) {
      const std::string path =
          dir / (std::string("x_") + McapCompressionName(c) + (chunked ? "_c" : "") + ".mcap");
      WriteSample(path, c, chunked);
      McapReader reader(path);
      ASSERT_EQ(reader.channels().size(), 2u);
      EXPECT_EQ(reader.channels().at(0).metadata.at("offered_qos_profiles"), "- {}");
      EXPECT_EQ(reader.message_counts().at(1), kMessages / 3);
      int i = 0;
      const McapReadSummary s = reader.ForEach([&](const McapMessage& m) {
        ASSERT_EQ(m.log_time, static_cast<uint64_t>(1000 + i));
        const auto expected = Payload(i);
        ASSERT_EQ(std::vector<uint8_t>(m.data, m.data + m.size), expected) << i;
        ++i;
      });
      EXPECT_EQ(i, kMessages);
      EXPECT_TRUE(s.has_summary);
      EXPECT_FALSE(s.cut_short);
      EXPECT_EQ(s.profile, "ros2");
      if (chunked) {
        EXPECT_GT(s.chunks, 3);
      }
      sizes[std::string(McapCompressionName(c)) + (chunked ? "_chunked" : "")] = fs::file_size(path);
    }
  }
}

TEST(Mcap, ARecordingCutShortImportsWhatIsWholeAndSaysWhatWasLost) {
  TempDir dir;
  WriteSample(dir / "full.mcap", McapCompression::kZstd, true);
  std::vector<uint8_t> bytes = ReadFile(dir / "full.mcap");
  bytes.resize(bytes.size() / 2);  // Inside a chunk, no summary, no footer.
  WriteFile(dir / "cut.mcap", bytes);
  McapReader reader(dir / "cut.mcap");
  long messages = 0;
  const McapReadSummary s = reader.ForEach([&](const McapMessage&) { ++messages; });
  EXPECT_TRUE(s.cut_short);
  EXPECT_FALSE(s.has_summary);
  EXPECT_GT(messages, kMessages / 4);
  EXPECT_LT(messages, kMessages);
  EXPECT_GT(s.lost_bytes, 0u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("lost"), std::string::npos);
  EXPECT_EQ(reader.message_counts().at(0) + reader.message_counts().at(1), messages);
}

TEST(Mcap, DamageIsRefusedNamingTheFileAndTheByte) {
  TempDir dir;
  WriteSample(dir / "ok.mcap", McapCompression::kNone, true);
  const std::vector<uint8_t> good = ReadFile(dir / "ok.mcap");
  // A flipped byte inside the first chunk's records: its CRC fails.
  const std::vector<size_t> chunks = RecordsWithOp(good, 0x06);
  ASSERT_GT(chunks.size(), 3u);
  const size_t chunk = chunks.front();
  std::vector<uint8_t> flipped = good;
  flipped[chunk + 200] ^= 0x40;
  WriteFile(dir / "crc.mcap", flipped);
  const std::string crc = ErrorOf(dir / "crc.mcap");
  EXPECT_NE(crc.find("CRC"), std::string::npos) << crc;
  EXPECT_NE(crc.find("crc.mcap"), std::string::npos) << crc;

  // A compression string whose length runs past its record.
  std::vector<uint8_t> unknown = good;
  const size_t compression_at = chunk + 9 + 8 + 8 + 8 + 4;  // The compression string's length.
  ASSERT_EQ(unknown[compression_at], 0u);
  unknown[compression_at + 3] = 0x7f;
  WriteFile(dir / "len.mcap", unknown);
  EXPECT_NE(ErrorOf(dir / "len.mcap").find("runs past"), std::string::npos) << ErrorOf(dir / "len.mcap");

  // A record length past the end of a file that has its footer.
  std::vector<uint8_t> past = good;
  past[chunk + 1 + 6] = 0x7f;
  WriteFile(dir / "past.mcap", past);
  EXPECT_NE(ErrorOf(dir / "past.mcap").find("past the end of the file"), std::string::npos)
      << ErrorOf(dir / "past.mcap");

  WriteFile(dir / "not.mcap", {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'});
  EXPECT_NE(ErrorOf(dir / "not.mcap").find("not an MCAP file"), std::string::npos);
}

TEST(Mcap, AnUnknownChunkCompressionIsNamed) {
  TempDir dir;
  WriteSample(dir / "z.mcap", McapCompression::kZstd, true);
  std::vector<uint8_t> bytes = ReadFile(dir / "z.mcap");
  // "zstd" -> "zst!" in every chunk of the data section.
  for (size_t chunk : RecordsWithOp(bytes, 0x06)) {
    const size_t name = chunk + 9 + 8 + 8 + 8 + 4 + 4;
    ASSERT_EQ(std::string(bytes.begin() + name, bytes.begin() + name + 4), "zstd");
    bytes[name + 3] = '!';
  }
  WriteFile(dir / "zbang.mcap", bytes);
  const std::string error = ErrorOf(dir / "zbang.mcap");
  EXPECT_NE(error.find("unknown compression 'zst!'"), std::string::npos) << error;
}

}  // namespace
}  // namespace twintag::rosbag2
