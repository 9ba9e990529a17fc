#pragma once
// A structural check of a bag file before librosbag opens it. librosbag
// allocates whatever length a record declares (a damaged 60 kB bag asked for
// 2.3 GB) and Debian's ros::Header::parse reads past a header whose field
// lengths lie (a heap overflow the fuzzer found), so every record header is
// checked the way they would parse it, and every length and position they
// would follow: records and their fields within the file, chunks (after
// decompression) within their declared size, index entries on record starts,
// chunk infos on chunks, the index position on a record. Nothing is
// interpreted beyond that: reading the messages stays librosbag's.

#include <cstdint>
#include <string>

namespace twintag::rosbag_io {

inline constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;

// Throws InputError naming the bag and the byte offset of the damage.
void CheckBagRecordLengths(const std::string& path);

}  // namespace twintag::rosbag_io
