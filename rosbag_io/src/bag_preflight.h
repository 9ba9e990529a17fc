#pragma once
// A walk over a bag file's top-level records before librosbag opens it:
// librosbag allocates whatever length a record declares (a damaged bag of
// 1 MB can ask for 4 GB), so lengths past the end of the file, an index
// position past it, and chunks declaring more than kMaxChunkBytes are refused
// here, naming the offset. It reads lengths and the few header fields that
// size allocations, nothing else: the records themselves are librosbag's.

#include <cstdint>
#include <string>

namespace twintag::rosbag_io {

inline constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;

// Throws InputError naming the bag.
void CheckBagRecordLengths(const std::string& path);

}  // namespace twintag::rosbag_io
