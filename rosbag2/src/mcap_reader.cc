#include <algorithm>
#include <cstring>
#include <fstream>

#include "byte_cursor.h"
#include "compression.h"
#include "mcap_records.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/mcap.h"

namespace twintag::rosbag2 {

namespace {

// A chunk's records are held in memory at once; rosbag2 writes 768 KiB to a
// few MiB (one large image makes one large chunk). Beyond this a declared
// size is damage, not data, and is not allocated.
constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 28;
constexpr uint64_t kFooterRecordBytes = 1 + 8 + 20;

const char* OpName(uint8_t op) {
  switch (op) {
    case kOpHeader:
      return "Header";
    case kOpFooter:
      return "Footer";
    case kOpSchema:
      return "Schema";
    case kOpChannel:
      return "Channel";
    case kOpMessage:
      return "Message";
    case kOpChunk:
      return "Chunk";
    case kOpMessageIndex:
      return "MessageIndex";
    case kOpChunkIndex:
      return "ChunkIndex";
    case kOpAttachment:
      return "Attachment";
    case kOpAttachmentIndex:
      return "AttachmentIndex";
    case kOpStatistics:
      return "Statistics";
    case kOpMetadata:
      return "Metadata";
    case kOpMetadataIndex:
      return "MetadataIndex";
    case kOpSummaryOffset:
      return "SummaryOffset";
    case kOpDataEnd:
      return "DataEnd";
    default:
      return "unknown-opcode";
  }
}

using Footer = McapFooter;

bool ReadAt(std::ifstream& in, uint64_t offset, uint8_t* out, size_t n) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
  return static_cast<size_t>(in.gcount()) == n;
}

Footer ReadFooter(std::ifstream& in, uint64_t file_size, const std::string& path) {
  Footer footer;
  if (file_size < 8 + 8 + kFooterRecordBytes) return footer;
  uint8_t tail[kFooterRecordBytes + 8];
  if (!ReadAt(in, file_size - sizeof(tail), tail, sizeof(tail))) return footer;
  if (std::memcmp(tail + kFooterRecordBytes, kMcapMagic, 8) != 0 || tail[0] != kOpFooter) return footer;
  ByteCursor c(tail + 1, kFooterRecordBytes - 1, path, {"Footer"}, file_size - sizeof(tail) + 1);
  if (c.U64() != 20) return footer;
  footer.present = true;
  footer.summary_start = c.U64();
  footer.summary_offset_start = c.U64();
  footer.summary_crc = c.U32();
  if (footer.summary_start > file_size - sizeof(tail)) c.Fail("summary_start is past the footer");
  return footer;
}

void ParseSchema(ByteCursor& c, std::map<uint16_t, McapSchema>* schemas) {
  McapSchema s;
  s.id = c.U16();
  s.name = c.String();
  s.encoding = c.String();
  const uint32_t n = c.U32();
  const uint8_t* data = c.Bytes(n, "schema data");
  s.data.assign(reinterpret_cast<const char*>(data), n);
  (*schemas)[s.id] = std::move(s);
}

void ParseChannel(ByteCursor& c, std::map<uint16_t, McapChannel>* channels) {
  McapChannel ch;
  ch.id = c.U16();
  ch.schema_id = c.U16();
  ch.topic = c.String();
  ch.message_encoding = c.String();
  ch.metadata = c.StringMap();
  (*channels)[ch.id] = std::move(ch);
}

// What one pass over the records updates.
struct PassState {
  McapReadSummary* summary;
  const std::function<void(const McapMessage&)>* on_message;  // Null: counting messages per channel.
  std::map<uint16_t, McapSchema>* schemas;
  std::map<uint16_t, McapChannel>* channels;
  std::map<uint16_t, long>* counts;
};

// One Header, Schema, Channel or Message record (others are skipped).
void HandleRecord(uint8_t op, ByteCursor& c, PassState* s) {
  if (op == kOpHeader) {
    s->summary->profile = c.String();
    s->summary->library = c.String();
  } else if (op == kOpSchema) {
    ParseSchema(c, s->schemas);
  } else if (op == kOpChannel) {
    ParseChannel(c, s->channels);
  } else if (op == kOpMessage) {
    McapMessage m;
    m.channel_id = c.U16();
    m.sequence = c.U32();
    m.log_time = c.U64();
    m.publish_time = c.U64();
    m.size = c.remaining();
    m.data = c.Bytes(m.size, "message data");
    if (s->channels->count(m.channel_id) == 0) {
      c.Fail("a message on channel " + std::to_string(m.channel_id) + ", which no Channel record defines");
    }
    ++s->summary->messages;
    if (s->on_message == nullptr) {
      ++(*s->counts)[m.channel_id];
    } else {
      (*s->on_message)(m);
    }
  }
}

// A Chunk record at byte `pos`: decompressed into *chunk, its CRC checked,
// its records handled.
void HandleChunk(ByteCursor& c, uint64_t pos, const std::string& path, std::vector<uint8_t>* chunk,
                 PassState* s) {
  ++s->summary->chunks;
  c.Skip(16);  // message_start_time, message_end_time
  const uint64_t uncompressed_size = c.U64();
  const uint32_t uncompressed_crc = c.U32();
  const std::string compression = c.String();
  const uint64_t records_length = c.U64();
  const uint8_t* records = c.Bytes(records_length, "chunk records");
  if (uncompressed_size > kMaxChunkBytes) {
    c.Fail("a chunk of " + std::to_string(uncompressed_size) +
           " uncompressed bytes is larger than any recording writes");
  }
  const std::string why = Decompress(compression, records, records_length, uncompressed_size, chunk);
  if (!why.empty()) c.Fail("chunk: " + why);
  if (uncompressed_crc != 0 && Crc32(0, chunk->data(), chunk->size()) != uncompressed_crc) {
    c.Fail("the chunk's CRC does not match its records (damaged chunk)");
  }
  ByteCursor inner(chunk->data(), chunk->size(), path, {"record", false, pos}, 0);
  while (inner.remaining() > 0) {
    const uint8_t inner_op = inner.U8();
    const uint64_t inner_length = inner.U64();
    const size_t start = inner.pos();
    ByteCursor r(inner.Bytes(inner_length, "record in chunk"), inner_length, path,
                 {OpName(inner_op), true, pos}, start);
    HandleRecord(inner_op, r, s);
  }
}

}  // namespace

const char* McapCompressionName(McapCompression compression) {
  switch (compression) {
    case McapCompression::kZstd:
      return "zstd";
    case McapCompression::kLz4:
      return "lz4";
    default:
      return "";
  }
}

McapReader::McapReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, ""}, "cannot open file");
  in.seekg(0, std::ios::end);
  file_size_ = static_cast<uint64_t>(in.tellg());
  uint8_t magic[8];
  if (file_size_ < 8 || !ReadAt(in, 0, magic, 8) || std::memcmp(magic, kMcapMagic, 8) != 0) {
    throw InputError({path, 0, ""}, "not an MCAP file (no MCAP magic at its start)");
  }
  footer_ = ReadFooter(in, file_size_, path_);
}

const std::map<uint16_t, McapSchema>& McapReader::schemas() {
  Scan();
  return schemas_;
}
const std::map<uint16_t, McapChannel>& McapReader::channels() {
  Scan();
  return channels_;
}
const std::map<uint16_t, long>& McapReader::message_counts() {
  Scan();
  return counts_;
}

void McapReader::Scan() {
  if (scanned_) return;
  scanned_ = true;
  std::ifstream in(path_, std::ios::binary);
  if (footer_.present && footer_.summary_start != 0) {
    // The summary's schemas, channels and statistics: no pass over the data.
    const uint64_t end = file_size_ - 8 - kFooterRecordBytes;
    std::vector<uint8_t> summary(end - footer_.summary_start + kFooterRecordBytes - 4);
    if (!ReadAt(in, footer_.summary_start, summary.data(), summary.size())) {
      throw InputError({path_, 0, ""}, "cannot read the summary section");
    }
    if (footer_.summary_crc != 0 && Crc32(0, summary.data(), summary.size()) != footer_.summary_crc) {
      throw InputError({path_, 0, ""},
                       "the summary section's CRC does not match the footer's (damaged file)");
    }
    ByteCursor c(summary.data(), end - footer_.summary_start, path_, {"summary"}, footer_.summary_start);
    bool have_statistics = false;
    std::map<uint16_t, long> counts;
    while (c.remaining() > 0) {
      const uint8_t op = c.U8();
      const uint64_t length = c.U64();
      ByteCursor r(c.Bytes(length, "summary record"), length, path_, {OpName(op)},
                   footer_.summary_start + c.pos() - length);
      if (op == kOpSchema) ParseSchema(r, &schemas_);
      if (op == kOpChannel) ParseChannel(r, &channels_);
      if (op == kOpStatistics) {
        r.Skip(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8);
        const uint32_t bytes = r.U32();
        ByteCursor m(r.Bytes(bytes, "channel_message_counts"), bytes, path_, {"Statistics"}, 0);
        while (m.remaining() > 0) {
          const uint16_t id = m.U16();
          counts[id] = static_cast<long>(m.U64());
        }
        have_statistics = true;
      }
    }
    if (have_statistics && !channels_.empty()) {
      for (const auto& [id, channel] : channels_) counts_[id] = counts.count(id) ? counts[id] : 0;
      return;
    }
  }
  schemas_.clear();
  channels_.clear();
  Pass(nullptr);
}

McapReadSummary McapReader::ForEach(const std::function<void(const McapMessage&)>& on_message) {
  Scan();
  return Pass(&on_message);
}

McapReadSummary McapReader::Pass(const std::function<void(const McapMessage&)>* on_message) {
  McapReadSummary summary;
  std::ifstream in(path_, std::ios::binary);
  const Footer& footer = footer_;
  summary.has_summary = footer.present;
  const bool counting = on_message == nullptr;
  if (counting) counts_.clear();
  std::vector<uint8_t> record, chunk;
  uint32_t crc = Crc32(0, reinterpret_cast<const uint8_t*>(kMcapMagic), 8);
  uint64_t pos = 8;

  PassState state{&summary, on_message, &schemas_, &channels_, &counts_};

  while (true) {
    const uint64_t left = file_size_ - pos;
    if (left < 9) {
      if (!footer.present) {
        summary.cut_short = left > 0;
        summary.lost_bytes = left;
      } else {
        throw InputError({path_, 0, ""}, "the data section ends at byte " + std::to_string(pos) +
                                             " without a DataEnd or Footer record");
      }
      break;
    }
    uint8_t head[9];
    if (!ReadAt(in, pos, head, 9))
      throw InputError({path_, 0, ""}, "cannot read at byte " + std::to_string(pos));
    const uint8_t op = head[0];
    uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= uint64_t{head[1 + i]} << (8 * i);
    if (length > left - 9) {
      if (footer.present) {
        throw InputError({path_, 0, ""}, std::string(OpName(op)) + " record at byte " + std::to_string(pos) +
                                             " declares " + std::to_string(length) +
                                             " bytes, past the end of the file (" +
                                             std::to_string(file_size_) + " bytes)");
      }
      summary.cut_short = true;
      summary.lost_bytes = left;
      break;
    }
    if (op == kOpFooter) break;
    if (op == kOpDataEnd) {
      uint8_t value[4] = {0, 0, 0, 0};
      if (length >= 4) ReadAt(in, pos + 9, value, 4);
      const uint32_t declared =
          uint32_t{value[0]} | uint32_t{value[1]} << 8 | uint32_t{value[2]} << 16 | uint32_t{value[3]} << 24;
      if (!counting && declared != 0 && declared != crc) {
        throw InputError({path_, 0, ""},
                         "the data section's CRC does not match its DataEnd record (damaged file)");
      }
      break;
    }
    const bool wanted =
        op == kOpHeader || op == kOpSchema || op == kOpChannel || op == kOpMessage || op == kOpChunk;
    if (!wanted) {  // Indexes, attachments, metadata: only the CRC needs their bytes.
      if (!counting) {
        record.resize(9 + length);
        if (!ReadAt(in, pos, record.data(), record.size())) throw InputError({path_, 0, ""}, "cannot read");
        crc = Crc32(crc, record.data(), record.size());
      }
      pos += 9 + length;
      continue;
    }
    if (length > kMaxChunkBytes) {
      throw InputError({path_, 0, ""}, std::string(OpName(op)) + " record at byte " + std::to_string(pos) +
                                           " of " + std::to_string(length) +
                                           " bytes is larger than any recording writes");
    }
    record.resize(9 + length);
    if (!ReadAt(in, pos, record.data(), record.size())) throw InputError({path_, 0, ""}, "cannot read");
    crc = Crc32(crc, record.data(), record.size());
    ByteCursor c(record.data() + 9, length, path_, {OpName(op), true}, pos + 9);
    if (op != kOpChunk) {
      HandleRecord(op, c, &state);
    } else {
      HandleChunk(c, pos, path_, &chunk, &state);
    }
    pos += 9 + length;
  }
  if (summary.cut_short) {
    summary.warnings.push_back(path_ + " ends inside a record (a recording cut short?): the " +
                               std::to_string(summary.lost_bytes) + " bytes after byte " +
                               std::to_string(file_size_ - summary.lost_bytes) + " are lost");
  }
  return summary;
}

}  // namespace twintag::rosbag2
