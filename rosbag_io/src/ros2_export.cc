#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "bag_writers.h"
#include "dataset_messages.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/rosbag2/mcap.h"
#include "twintag/rosbag2/metadata.h"
#include "twintag/rosbag2/sqlite_bag.h"
#include "twintag/rosmsg/cdr_messages.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {

namespace fs = std::filesystem;
using rosbag2::BagMetadata;

namespace {

int64_t Nanoseconds(double t) {
  const rosmsg::Time stamp = rosmsg::Time::FromSeconds(t);
  return int64_t{stamp.sec} * 1000000000 + stamp.nanosec;
}

// What a ROS 2 driver offers: reliable and volatile, /tf_static transient
// local as tf2_ros's static broadcaster does.
rosbag2::QosProfile QosOf(const OutTopic& topic) {
  rosbag2::QosProfile qos;
  if (topic.latched) qos.durability = rosbag2::QosProfile::Durability::kTransientLocal;
  return qos;
}

// One storage file, MCAP or sqlite3.
class Storage {
 public:
  virtual ~Storage() = default;
  virtual void AddTopic(const OutTopic& topic, const std::string& qos, const std::string& hash) = 0;
  virtual void Write(int topic, int64_t t, const std::vector<uint8_t>& data) = 0;
  virtual void Close(const BagMetadata& metadata) = 0;
};

class McapStorage : public Storage {
 public:
  McapStorage(const std::string& path, rosbag2::McapCompression compression) {
    rosbag2::McapWriterOptions options;
    options.compression = compression;
    options.library = "twintag (rosbag2 MCAP layout)";
    writer_ = std::make_unique<rosbag2::McapWriter>(path, options);
  }
  void AddTopic(const OutTopic& topic, const std::string& qos, const std::string& hash) override {
    auto schema = schemas_.find(topic.type);
    if (schema == schemas_.end()) {
      const uint16_t id = writer_->AddSchema(topic.type, "ros2msg", *rosmsg::MessageDefinition(topic.type));
      schema = schemas_.emplace(topic.type, id).first;
    }
    std::map<std::string, std::string> metadata = {{"offered_qos_profiles", qos}};
    if (!hash.empty()) metadata["topic_type_hash"] = hash;
    channels_.push_back(writer_->AddChannel(schema->second, topic.name, "cdr", metadata));
  }
  void Write(int topic, int64_t t, const std::vector<uint8_t>& data) override {
    writer_->Write(channels_[topic], static_cast<uint64_t>(t), static_cast<uint64_t>(t), data.data(),
                   data.size());
  }
  void Close(const BagMetadata& metadata) override {
    // rosbag2 from Iron on keeps the bag's metadata in the file itself.
    if (metadata.version >= 9) {
      writer_->AddMetadata("rosbag2", {{"serialized_metadata", rosbag2::MetadataYaml(metadata, false)},
                                       {"ROS_DISTRO", metadata.ros_distro}});
    }
    writer_->Close();
  }

 private:
  std::unique_ptr<rosbag2::McapWriter> writer_;
  std::map<std::string, uint16_t> schemas_;
  std::vector<uint16_t> channels_;
};

class SqliteStorage : public Storage {
 public:
  SqliteStorage(const std::string& path, rosbag2::RosDistro distro)
      : writer_(path, rosbag2::SqliteSchemaVersion(distro), rosbag2::DistroName(distro)) {}
  void AddTopic(const OutTopic& topic, const std::string& qos, const std::string& hash) override {
    ids_.push_back(
        writer_.AddTopic(topic.name, topic.type, qos, hash, *rosmsg::MessageDefinition(topic.type)));
  }
  void Write(int topic, int64_t t, const std::vector<uint8_t>& data) override {
    writer_.Write(ids_[topic], t, data.data(), data.size());
  }
  void Close(const BagMetadata& metadata) override {
    writer_.Close(metadata.version, rosbag2::MetadataYaml(metadata));
  }

 private:
  rosbag2::SqliteBagWriter writer_;
  std::vector<int> ids_;
};

rosbag2::McapCompression McapCompressionOf(const RosbagExportOptions& options) {
  if (!options.compression_given) return rosbag2::McapCompression::kZstd;
  if (options.compression == BagCompression::kLz4) return rosbag2::McapCompression::kLz4;
  if (options.compression == BagCompression::kZstd) return rosbag2::McapCompression::kZstd;
  return rosbag2::McapCompression::kNone;
}

}  // namespace

RosbagExportSummary ExportRos2(const std::string& dataset_dir, const std::string& bag_path,
                               const RosbagExportOptions& options) {
  const Dataset d = Dataset::Load(dataset_dir);
  if (fs::exists(bag_path) && !options.overwrite) {
    throw InputError({bag_path, 0, ""}, "already exists (use --overwrite to replace it)");
  }
  const DatasetMessages messages(d, dataset_dir, options.compressed_images);
  const rosbag2::RosDistro distro =
      options.distro == BagDistro::kHumble ? rosbag2::RosDistro::kHumble : rosbag2::RosDistro::kJazzy;
  const bool mcap = options.format == BagFormat::kMcap;
  // `ros2 bag record -o NAME` writes NAME/NAME_0.<ext> and NAME/metadata.yaml.
  fs::path name = fs::path(bag_path).lexically_normal();
  if (name.filename().empty()) name = name.parent_path();
  const std::string file = name.filename().string() + "_0." + (mcap ? "mcap" : "db3");

  AtomicDirectory out(bag_path, options.overwrite);
  const std::string staging_file = (fs::path(out.staging_path()) / file).string();
  std::unique_ptr<Storage> storage;
  if (mcap) {
    storage = std::make_unique<McapStorage>(staging_file, McapCompressionOf(options));
  } else {
    storage = std::make_unique<SqliteStorage>(staging_file, distro);
  }

  rosbag2::BagMetadata metadata;
  metadata.version = rosbag2::MetadataVersion(distro);
  metadata.storage_identifier = mcap ? "mcap" : "sqlite3";
  metadata.relative_file_paths = {file};
  metadata.ros_distro = rosbag2::DistroName(distro);
  const bool hashes = distro != rosbag2::RosDistro::kHumble;  // Iron and later carry type hashes.
  for (const OutTopic& t : messages.topics()) {
    rosbag2::Bag2Topic topic;
    topic.name = t.name;
    topic.type = t.type;
    topic.type_hash = hashes ? *rosmsg::TypeHash(t.type) : "";
    metadata.topics.push_back(topic);
    metadata.qos.push_back(QosOf(t));
    storage->AddTopic(t, rosbag2::OfferedQosText(QosOf(t), metadata.version), topic.type_hash);
  }

  Progress progress("export", static_cast<long>(messages.size()), options.progress);
  long done = 0;
  messages.ForEach([&](const OutEvent& e) {
    const std::vector<uint8_t> cdr =
        std::visit([](const auto& m) { return rosmsg::EncodeCdr(m); }, e.message);
    storage->Write(e.topic, Nanoseconds(e.t), cdr);
    ++metadata.topics[e.topic].messages;
    ++metadata.message_count;
    progress.Update(++done);
  });
  progress.Finish();
  metadata.starting_time_ns = Nanoseconds(messages.start_s());
  metadata.duration_ns = Nanoseconds(messages.end_s()) - metadata.starting_time_ns;
  const std::string yaml = rosbag2::MetadataYaml(metadata);
  storage->Close(metadata);
  storage.reset();
  {
    std::ofstream meta((fs::path(out.staging_path()) / "metadata.yaml").string());
    meta << yaml;
    if (!meta) throw JobError("cannot write " + bag_path + "/metadata.yaml");
  }
  out.Commit();

  RosbagExportSummary summary;
  for (const rosbag2::Bag2Topic& t : metadata.topics) {
    if (t.messages > 0) summary.topics.push_back({t.name, t.type, t.messages});
  }
  summary.start_s = messages.start_s();
  summary.end_s = messages.end_s();
  summary.files = {(fs::path(bag_path) / file).string(), (fs::path(bag_path) / "metadata.yaml").string()};
  summary.bytes = static_cast<long>(fs::file_size(summary.files[0]));
  return summary;
}

}  // namespace twintag::rosbag_io
