#include <algorithm>
#include <cstring>
#include <fstream>

#include "compression.h"
#include "mcap_records.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/mcap.h"

namespace twintag::rosbag2 {

namespace {

// One record's content, little-endian as MCAP stores everything.
class Bytes {
 public:
  void U8(uint8_t v) { out_.push_back(v); }
  void U16(uint16_t v) { Fixed(v); }
  void U32(uint32_t v) { Fixed(v); }
  void U64(uint64_t v) { Fixed(v); }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void Raw(const uint8_t* data, size_t n) { out_.insert(out_.end(), data, data + n); }
  void Map(const std::map<std::string, std::string>& m) {
    Bytes entries;
    for (const auto& [k, v] : m) {
      entries.String(k);
      entries.String(v);
    }
    U32(static_cast<uint32_t>(entries.size()));
    Raw(entries.data(), entries.size());
  }
  const uint8_t* data() const { return out_.data(); }
  size_t size() const { return out_.size(); }
  void clear() { out_.clear(); }
  std::vector<uint8_t>& vector() { return out_; }

 private:
  template <typename T>
  void Fixed(T v) {
    for (size_t i = 0; i < sizeof(T); ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> out_;
};

void AppendRecord(uint8_t op, const Bytes& content, Bytes* out) {
  out->U8(op);
  out->U64(content.size());
  out->Raw(content.data(), content.size());
}

struct ChunkIndex {
  uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

}  // namespace

class McapWriter::Impl {
 public:
  Impl(const std::string& path, const McapWriterOptions& options) : path_(path), options_(options) {
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw JobError("cannot write " + path);
    Emit(reinterpret_cast<const uint8_t*>(kMcapMagic), 8);
    Bytes header;
    header.String("ros2");
    header.String(options.library);
    EmitRecord(kOpHeader, header);
  }

  uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
    Bytes r;
    const uint16_t id = static_cast<uint16_t>(schema_records_.size() + 1);
    r.U16(id);
    r.String(name);
    r.String(encoding);
    r.U32(static_cast<uint32_t>(data.size()));
    r.Raw(reinterpret_cast<const uint8_t*>(data.data()), data.size());
    EmitRecord(kOpSchema, r);
    schema_records_.push_back(std::move(r));
    return id;
  }

  uint16_t AddChannel(uint16_t schema_id, const std::string& topic, const std::string& encoding,
                      const std::map<std::string, std::string>& metadata) {
    Bytes r;
    const uint16_t id = static_cast<uint16_t>(channel_records_.size());  // rosbag2 counts channels from 0.
    r.U16(id);
    r.U16(schema_id);
    r.String(topic);
    r.String(encoding);
    r.Map(metadata);
    EmitRecord(kOpChannel, r);
    channel_records_.push_back(std::move(r));
    counts_[id] = 0;
    return id;
  }

  void Write(uint16_t channel, uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size) {
    Bytes m;
    m.U16(channel);
    m.U32(sequence_++);
    m.U64(log_time);
    m.U64(publish_time);
    m.Raw(data, size);
    ++counts_[channel];
    ++messages_;
    start_time_ = messages_ == 1 ? log_time : std::min(start_time_, log_time);
    end_time_ = std::max(end_time_, log_time);
    if (!options_.chunked) {
      EmitRecord(kOpMessage, m);
      return;
    }
    if (chunk_.size() == 0) chunk_start_ = chunk_end_ = log_time;
    chunk_start_ = std::min(chunk_start_, log_time);
    chunk_end_ = std::max(chunk_end_, log_time);
    chunk_index_[channel].push_back({log_time, chunk_.size()});
    AppendRecord(kOpMessage, m, &chunk_);
    if (chunk_.size() >= options_.chunk_size) FlushChunk();
  }

  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
    FlushChunk();  // Outside chunks, as every MCAP writer puts them.
    Bytes r;
    r.String(name);
    r.Map(metadata);
    Bytes index;
    index.U64(offset_);
    index.U64(9 + r.size());
    index.String(name);
    EmitRecord(kOpMetadata, r);
    metadata_indexes_.push_back(std::move(index));
  }

  void Close() {
    FlushChunk();
    Bytes data_end;
    data_end.U32(crc_);
    EmitRecord(kOpDataEnd, data_end);

    const uint64_t summary_start = offset_;
    summary_crc_ = 0;
    in_summary_ = true;
    std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;
    auto group = [&](uint8_t op, const std::vector<Bytes>& records) {
      if (records.empty()) return;
      const uint64_t start = offset_;
      for (const Bytes& r : records) EmitRecord(op, r);
      groups.push_back({op, {start, offset_ - start}});
    };
    group(kOpSchema, schema_records_);
    group(kOpChannel, channel_records_);
    Bytes statistics;
    statistics.U64(messages_);
    statistics.U16(static_cast<uint16_t>(schema_records_.size()));
    statistics.U32(static_cast<uint32_t>(channel_records_.size()));
    statistics.U32(0);  // attachments
    statistics.U32(static_cast<uint32_t>(metadata_indexes_.size()));
    statistics.U32(static_cast<uint32_t>(chunks_.size()));
    statistics.U64(start_time_);
    statistics.U64(end_time_);
    Bytes counts;
    for (const auto& [id, n] : counts_) {
      counts.U16(id);
      counts.U64(static_cast<uint64_t>(n));
    }
    statistics.U32(static_cast<uint32_t>(counts.size()));
    statistics.Raw(counts.data(), counts.size());
    group(kOpStatistics, {statistics});
    std::vector<Bytes> chunk_records;
    for (const ChunkIndex& c : chunks_) {
      Bytes r;
      r.U64(c.start_time);
      r.U64(c.end_time);
      r.U64(c.offset);
      r.U64(c.length);
      Bytes offsets;
      for (const auto& [id, at] : c.message_index_offsets) {
        offsets.U16(id);
        offsets.U64(at);
      }
      r.U32(static_cast<uint32_t>(offsets.size()));
      r.Raw(offsets.data(), offsets.size());
      r.U64(c.message_index_length);
      r.String(McapCompressionName(options_.compression));
      r.U64(c.compressed_size);
      r.U64(c.uncompressed_size);
      chunk_records.push_back(std::move(r));
    }
    group(kOpChunkIndex, chunk_records);
    group(kOpMetadataIndex, metadata_indexes_);
    const uint64_t summary_offset_start = offset_;
    for (const auto& [op, range] : groups) {
      Bytes r;
      r.U8(op);
      r.U64(range.first);
      r.U64(range.second);
      EmitRecord(kOpSummaryOffset, r);
    }
    // The footer's CRC covers the summary up to its own summary_crc field.
    Bytes footer_head;
    footer_head.U8(kOpFooter);
    footer_head.U64(20);
    footer_head.U64(summary_start);
    footer_head.U64(summary_offset_start);
    Emit(footer_head.data(), footer_head.size());
    Bytes crc;
    crc.U32(summary_crc_);
    Emit(crc.data(), crc.size());
    Emit(reinterpret_cast<const uint8_t*>(kMcapMagic), 8);
    out_.flush();
    if (!out_) throw JobError("cannot write " + path_);
    out_.close();
    closed_ = true;
  }

  bool closed() const { return closed_; }

 private:
  void FlushChunk() {
    if (chunk_.size() == 0) return;
    ChunkIndex index;
    index.start_time = chunk_start_;
    index.end_time = chunk_end_;
    index.offset = offset_;
    index.uncompressed_size = chunk_.size();
    compressed_.clear();
    try {
      Compress(McapCompressionName(options_.compression), chunk_.data(), chunk_.size(), &compressed_);
    } catch (const std::runtime_error& e) {
      throw JobError("cannot compress a chunk of " + path_ + ": " + e.what());
    }
    index.compressed_size = compressed_.size();
    Bytes r;
    r.U64(chunk_start_);
    r.U64(chunk_end_);
    r.U64(chunk_.size());
    r.U32(Crc32(0, chunk_.data(), chunk_.size()));
    r.String(McapCompressionName(options_.compression));
    r.U64(compressed_.size());
    r.Raw(compressed_.data(), compressed_.size());
    EmitRecord(kOpChunk, r);
    index.length = offset_ - index.offset;
    const uint64_t indexes_start = offset_;
    for (const auto& [channel, entries] : chunk_index_) {
      Bytes mi;
      mi.U16(channel);
      mi.U32(static_cast<uint32_t>(entries.size() * 16));
      for (const auto& [time, at] : entries) {
        mi.U64(time);
        mi.U64(at);
      }
      index.message_index_offsets[channel] = offset_;
      EmitRecord(kOpMessageIndex, mi);
    }
    index.message_index_length = offset_ - indexes_start;
    chunks_.push_back(std::move(index));
    chunk_.clear();
    chunk_index_.clear();
  }

  void EmitRecord(uint8_t op, const Bytes& content) {
    uint8_t head[9];
    head[0] = op;
    for (int i = 0; i < 8; ++i)
      head[1 + i] = static_cast<uint8_t>(static_cast<uint64_t>(content.size()) >> (8 * i));
    Emit(head, 9);
    Emit(content.data(), content.size());
  }
  void Emit(const uint8_t* data, size_t n) {
    out_.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
    if (in_summary_) {
      summary_crc_ = Crc32(summary_crc_, data, n);
    } else {
      crc_ = Crc32(crc_, data, n);
    }
    offset_ += n;
  }

  std::string path_;
  McapWriterOptions options_;
  std::ofstream out_;
  uint64_t offset_ = 0;
  uint32_t crc_ = 0, summary_crc_ = 0;
  bool in_summary_ = false, closed_ = false;
  std::vector<Bytes> schema_records_, channel_records_;
  std::map<uint16_t, long> counts_;
  uint64_t messages_ = 0, start_time_ = 0, end_time_ = 0;
  uint32_t sequence_ = 0;
  Bytes chunk_;
  std::vector<uint8_t> compressed_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  std::vector<Bytes> metadata_indexes_;
};

McapWriter::McapWriter(const std::string& path, const McapWriterOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}
McapWriter::~McapWriter() = default;
uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  return impl_->AddSchema(name, encoding, data);
}
uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  return impl_->AddChannel(schema_id, topic, message_encoding, metadata);
}
void McapWriter::Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data,
                       size_t size) {
  impl_->Write(channel_id, log_time, publish_time, data, size);
}
void McapWriter::AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  impl_->AddMetadata(name, metadata);
}
void McapWriter::Close() { impl_->Close(); }

}  // namespace twintag::rosbag2
