#include "twintag/rosbag2/metadata.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "twintag/common/errors.h"

namespace twintag::rosbag2 {

namespace fs = std::filesystem;

namespace {

// RMW_DURATION_INFINITE (INT64_MAX ns) as rosbag2 writes it.
constexpr int64_t kInfiniteSec = 9223372036;
constexpr int64_t kInfiniteNsec = 854775807;

void EmitDuration(YAML::Emitter& out, const char* key) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << "sec" << YAML::Value
      << kInfiniteSec << YAML::Key << "nsec" << YAML::Value << kInfiniteNsec << YAML::EndMap;
}

// One publisher's offered QoS. What `ros2 bag record` sees of a publisher
// over DDS has no history or depth (unknown, 0).
void EmitQos(YAML::Emitter& out, const QosProfile& q, int version) {
  const bool named = version >= 9;
  const bool reliable = q.reliability == QosProfile::Reliability::kReliable;
  const bool transient = q.durability == QosProfile::Durability::kTransientLocal;
  out << YAML::BeginMap;
  out << YAML::Key << "history" << YAML::Value;
  named ? out << "unknown" : out << 3;
  out << YAML::Key << "depth" << YAML::Value << 0;
  out << YAML::Key << "reliability" << YAML::Value;
  named ? out << (reliable ? "reliable" : "best_effort") : out << (reliable ? 1 : 2);
  out << YAML::Key << "durability" << YAML::Value;
  named ? out << (transient ? "transient_local" : "volatile") : out << (transient ? 1 : 2);
  EmitDuration(out, "deadline");
  EmitDuration(out, "lifespan");
  out << YAML::Key << "liveliness" << YAML::Value;
  named ? out << "automatic" : out << 1;
  EmitDuration(out, "liveliness_lease_duration");
  out << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value << false;
  out << YAML::EndMap;
}

}  // namespace

const char* DistroName(RosDistro distro) { return distro == RosDistro::kHumble ? "humble" : "jazzy"; }
int MetadataVersion(RosDistro distro) { return distro == RosDistro::kHumble ? 5 : 9; }
int SqliteSchemaVersion(RosDistro distro) { return distro == RosDistro::kHumble ? 3 : 4; }

std::string OfferedQosText(const QosProfile& qos, int version) {
  YAML::Emitter out;
  out << YAML::BeginSeq;
  EmitQos(out, qos, version);
  out << YAML::EndSeq;
  return out.c_str();
}

std::optional<BagMetadata> ReadMetadata(const std::string& folder) {
  const std::string path = (fs::path(folder) / "metadata.yaml").string();
  if (!fs::exists(path)) return std::nullopt;
  BagMetadata m;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node info = root["rosbag2_bagfile_information"];
    if (!info || !info.IsMap()) {
      throw InputError({path, 0, "rosbag2_bagfile_information"}, "not a rosbag2 metadata.yaml");
    }
    m.version = info["version"] ? info["version"].as<int>() : 0;
    if (info["storage_identifier"]) m.storage_identifier = info["storage_identifier"].as<std::string>();
    if (const YAML::Node files = info["relative_file_paths"]; files && files.IsSequence()) {
      for (const YAML::Node& f : files) m.relative_file_paths.push_back(f.as<std::string>());
    }
    if (info["compression_format"]) m.compression_format = info["compression_format"].as<std::string>();
    if (info["compression_mode"]) m.compression_mode = info["compression_mode"].as<std::string>();
    if (info["ros_distro"]) m.ros_distro = info["ros_distro"].as<std::string>();
    if (const YAML::Node topics = info["topics_with_message_count"]; topics && topics.IsSequence()) {
      for (const YAML::Node& t : topics) {
        Bag2Topic topic;
        topic.name = t["topic_metadata"]["name"].as<std::string>();
        topic.type = t["topic_metadata"]["type"].as<std::string>();
        topic.messages = t["message_count"] ? t["message_count"].as<long>() : 0;
        m.topics.push_back(topic);
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError({path, e.mark.line + 1, ""}, std::string("not a rosbag2 metadata.yaml: ") + e.what());
  }
  if (!m.compression_format.empty() && !m.compression_mode.empty() && m.compression_mode != "NONE" &&
      m.compression_mode != "none") {
    throw InputError({path, 0, "compression_mode"},
                     "the bag is compressed as whole files (rosbag2_compression " + m.compression_mode +
                         ", " + m.compression_format +
                         "); decompress it with `ros2 bag convert`, or record with "
                         "MCAP's chunk compression instead");
  }
  return m;
}

std::string MetadataYaml(const BagMetadata& m, bool wrapped) {
  YAML::Emitter out;
  if (wrapped) out << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value;
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << m.version;
  out << YAML::Key << "storage_identifier" << YAML::Value << m.storage_identifier;
  out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
      << m.duration_ns << YAML::EndMap;
  out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
      << "nanoseconds_since_epoch" << YAML::Value << m.starting_time_ns << YAML::EndMap;
  out << YAML::Key << "message_count" << YAML::Value << m.message_count;
  out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (size_t i = 0; i < m.topics.size(); ++i) {
    const Bag2Topic& t = m.topics[i];
    const QosProfile qos = i < m.qos.size() ? m.qos[i] : QosProfile{};
    out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << t.name;
    out << YAML::Key << "type" << YAML::Value << t.type;
    out << YAML::Key << "serialization_format" << YAML::Value << t.serialization_format;
    out << YAML::Key << "offered_qos_profiles" << YAML::Value;
    if (m.version >= 9) {
      out << YAML::BeginSeq;
      EmitQos(out, qos, m.version);
      out << YAML::EndSeq;
    } else {
      out << OfferedQosText(qos, m.version);
    }
    if (m.version >= 7) out << YAML::Key << "type_description_hash" << YAML::Value << t.type_hash;
    out << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << t.messages << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "compression_format" << YAML::Value << "";
  out << YAML::Key << "compression_mode" << YAML::Value << "";
  out << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq;
  for (const std::string& f : m.relative_file_paths) out << f;
  out << YAML::EndSeq;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const std::string& f : m.relative_file_paths) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << f;
    out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
        << "nanoseconds_since_epoch" << YAML::Value << m.starting_time_ns << YAML::EndMap;
    out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
        << YAML::Value << m.duration_ns << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << m.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (m.version >= 6) {
    out << YAML::Key << "custom_data" << YAML::Value << YAML::Null;
  }
  if (m.version >= 8) out << YAML::Key << "ros_distro" << YAML::Value << m.ros_distro;
  out << YAML::EndMap;
  if (wrapped) out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace twintag::rosbag2
