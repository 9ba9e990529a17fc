#pragma once
// MCAP record opcodes (mcap.dev/spec).
#include <cstdint>

namespace twintag::rosbag2 {

inline constexpr uint8_t kOpHeader = 0x01, kOpFooter = 0x02, kOpSchema = 0x03, kOpChannel = 0x04,
                         kOpMessage = 0x05, kOpChunk = 0x06, kOpMessageIndex = 0x07, kOpChunkIndex = 0x08,
                         kOpAttachment = 0x09, kOpAttachmentIndex = 0x0A, kOpStatistics = 0x0B,
                         kOpMetadata = 0x0C, kOpMetadataIndex = 0x0D, kOpSummaryOffset = 0x0E,
                         kOpDataEnd = 0x0F;

}  // namespace twintag::rosbag2
