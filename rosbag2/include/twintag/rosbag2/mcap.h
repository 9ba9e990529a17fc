#pragma once
// MCAP (mcap.dev/spec, version 0) as rosbag2_storage_mcap writes it: profile
// "ros2", schemas in "ros2msg", messages in "cdr". Written against the
// specification; no MCAP library (Debian has none).
//
// The reader streams the data section record by record (a chunk at a time
// in memory), so a file is never loaded whole and a recording without its
// summary section (cut short by a crash) still reads. Checked: the magic,
// every record length against the file, chunk CRCs and sizes where present,
// the data section CRC, and the summary CRC.

#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace twintag::rosbag2 {

inline constexpr char kMcapMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

struct McapSchema {
  uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};
struct McapChannel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;  // Nanoseconds.
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// What one pass found besides the messages.
struct McapReadSummary {
  std::string profile, library;
  long messages = 0, chunks = 0;
  bool has_summary = false;  // A footer and the closing magic.
  bool cut_short = false;    // No footer: the file ends inside a record.
  uint64_t lost_bytes = 0;   // With cut_short: bytes after the last whole record.
  std::vector<std::string> warnings;
};

// The Footer record, when the file ends with one and its closing magic.
struct McapFooter {
  bool present = false;
  uint64_t summary_start = 0, summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

class McapReader {
 public:
  // Throws InputError naming the file for a file that is not MCAP.
  explicit McapReader(const std::string& path);

  // Every schema and channel, and each channel's message count, from one
  // pass over the data section (chunks are decompressed; messages not kept).
  const std::map<uint16_t, McapSchema>& schemas();
  const std::map<uint16_t, McapChannel>& channels();
  const std::map<uint16_t, long>& message_counts();

  // Each message in file order. Throws InputError naming the file and the
  // byte offset of a damaged record, chunk or CRC.
  McapReadSummary ForEach(const std::function<void(const McapMessage&)>& on_message);

  const std::string& path() const { return path_; }
  uint64_t file_size() const { return file_size_; }

 private:
  void Scan();
  McapReadSummary Pass(const std::function<void(const McapMessage&)>* on_message);

  std::string path_;
  uint64_t file_size_ = 0;
  McapFooter footer_;  // Read once, at opening.
  bool scanned_ = false;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  std::map<uint16_t, long> counts_;
};

enum class McapCompression { kNone, kZstd, kLz4 };
const char* McapCompressionName(McapCompression compression);  // "", "zstd", "lz4"

struct McapWriterOptions {
  McapCompression compression = McapCompression::kZstd;
  uint64_t chunk_size = 4 * 1024 * 1024;  // Uncompressed bytes per chunk (rosbag2's default 786432..4 MiB).
  bool chunked = true;
  std::string library = "twintag";
};

// Writes Header, the data section (chunks with their message indexes, or bare
// messages), DataEnd with the data CRC, and the summary section (schemas,
// channels, statistics, chunk indexes, summary offsets) with the footer's CRC.
class McapWriter {
 public:
  McapWriter(const std::string& path, const McapWriterOptions& options);  // Throws JobError.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata);
  void Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size);
  // A Metadata record (rosbag2 from Iron on keeps metadata.yaml's content in
  // one named "rosbag2"), indexed in the summary.
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  void Close();  // Throws JobError if the file cannot be written.

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twintag::rosbag2
