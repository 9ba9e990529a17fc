#pragma once
// metadata.yaml of a rosbag2 folder (rosbag2_storage/yaml.hpp): read for
// Humble's version 5 through Jazzy's 9 (only what finding the files and the
// topics needs), written as version 5 (Humble) or 9 (Jazzy).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twintag/rosbag2/bag2.h"

namespace twintag::rosbag2 {

enum class RosDistro { kHumble, kJazzy };
const char* DistroName(RosDistro distro);
int MetadataVersion(RosDistro distro);      // 5, 9
int SqliteSchemaVersion(RosDistro distro);  // 3, 4

struct BagMetadata {
  int version = 9;
  std::string storage_identifier;  // "mcap", "sqlite3"
  std::vector<std::string> relative_file_paths;
  int64_t starting_time_ns = 0, duration_ns = 0;
  uint64_t message_count = 0;
  std::vector<Bag2Topic> topics;
  std::vector<QosProfile> qos;  // One per topic, for writing.
  std::string compression_format, compression_mode;
  std::string ros_distro;
};

// nullopt when the folder has no metadata.yaml; InputError naming the file
// and the field when it is not one.
std::optional<BagMetadata> ReadMetadata(const std::string& folder);

// The text of metadata.yaml (also stored in a .db3's metadata table); without
// the top-level rosbag2_bagfile_information key with `wrapped` false, as
// rosbag2 stores it in an MCAP's "rosbag2" Metadata record.
std::string MetadataYaml(const BagMetadata& metadata, bool wrapped = true);

// offered_qos_profiles as rosbag2 stores it for one publisher with `qos`:
// integers before version 9, names from 9 on.
std::string OfferedQosText(const QosProfile& qos, int version);

}  // namespace twintag::rosbag2
