#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "storage_reader.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/bag2.h"
#include "twintag/rosbag2/mcap.h"
#include "twintag/rosbag2/metadata.h"

namespace twintag::rosbag2 {

namespace fs = std::filesystem;

namespace {

class McapStorage : public StorageReader {
 public:
  explicit McapStorage(const std::string& path) : reader_(path) {}

  std::vector<Bag2Topic> Topics() override {
    std::vector<Bag2Topic> topics;
    const auto& counts = reader_.message_counts();
    for (const auto& [id, channel] : reader_.channels()) {
      Bag2Topic t;
      t.name = channel.topic;
      const auto schema = reader_.schemas().find(channel.schema_id);
      if (schema != reader_.schemas().end()) t.type = schema->second.name;
      t.serialization_format = channel.message_encoding;
      if (auto q = channel.metadata.find("offered_qos_profiles"); q != channel.metadata.end()) {
        t.offered_qos_profiles = q->second;
      }
      if (auto h = channel.metadata.find("topic_type_hash"); h != channel.metadata.end())
        t.type_hash = h->second;
      t.messages = counts.count(id) ? counts.at(id) : 0;
      // rosbag2 makes one channel per topic; a topic on several channels is
      // one topic here, its counts summed.
      auto same =
          std::find_if(topics.begin(), topics.end(), [&](const Bag2Topic& o) { return o.name == t.name; });
      if (same != topics.end()) {
        if (same->type != t.type) {
          throw InputError({reader_.path(), 0, ""},
                           "topic " + t.name + " carries two types: " + same->type + " and " + t.type);
        }
        same->messages += t.messages;
      } else {
        topics.push_back(t);
      }
    }
    return topics;
  }

  void ForEach(const std::set<std::string>&,
               const std::function<void(const StoredMessage&)>& on_message) override {
    const auto& channels = reader_.channels();
    const McapReadSummary summary = reader_.ForEach([&](const McapMessage& m) {
      StoredMessage s;
      s.topic = &channels.at(m.channel_id).topic;
      s.log_time_ns = static_cast<int64_t>(m.log_time);
      s.data = m.data;
      s.size = m.size;
      on_message(s);
    });
    warnings_ = summary.warnings;
  }
  std::vector<std::string> Warnings() const override { return warnings_; }

 private:
  McapReader reader_;
  std::vector<std::string> warnings_;
};

std::vector<std::string> StorageFilesIn(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const StorageFormat f = DetectStorageFormat(entry.path().string());
    if (f == StorageFormat::kMcap || f == StorageFormat::kSqlite3) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());  // rosbag2 numbers its splits: name_0, name_1, ...
  return files;
}

}  // namespace

std::unique_ptr<StorageReader> OpenMcapStorage(const std::string& path) {
  return std::make_unique<McapStorage>(path);
}

StorageFormat DetectStorageFormat(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof(head));
  const auto n = static_cast<size_t>(in.gcount());
  if (n >= 8 && std::memcmp(head, kMcapMagic, 8) == 0) return StorageFormat::kMcap;
  if (n >= 16 && std::memcmp(head, "SQLite format 3\0", 16) == 0) return StorageFormat::kSqlite3;
  if (n >= 13 && std::memcmp(head, "#ROSBAG V2.0\n", 13) == 0) return StorageFormat::kRos1;
  return StorageFormat::kUnknown;
}

const char* StorageName(StorageFormat format) {
  switch (format) {
    case StorageFormat::kRos1:
      return "ros1";
    case StorageFormat::kMcap:
      return "mcap";
    case StorageFormat::kSqlite3:
      return "sqlite3";
    default:
      return "unknown";
  }
}

Bag2Reader::Bag2Reader(const std::string& path) {
  if (fs::is_directory(path)) {
    const std::optional<BagMetadata> metadata = ReadMetadata(path);
    if (metadata && !metadata->relative_file_paths.empty()) {
      for (const std::string& f : metadata->relative_file_paths) {
        const std::string file = (fs::path(path) / f).string();
        if (!fs::is_regular_file(file)) {
          throw InputError({(fs::path(path) / "metadata.yaml").string(), 0, "relative_file_paths"},
                           "lists " + f + ", which is not in the folder");
        }
        files_.push_back(file);
      }
    } else {
      files_ = StorageFilesIn(path);
    }
    if (files_.empty()) {
      throw InputError({path, 0, ""}, "the folder holds no rosbag2 storage file (.mcap or .db3 by content)");
    }
  } else if (fs::is_regular_file(path)) {
    files_.push_back(path);
  } else {
    throw InputError({path, 0, ""}, "cannot open file");
  }
  for (const std::string& file : files_) {
    const StorageFormat f = DetectStorageFormat(file);
    if (f != StorageFormat::kMcap && f != StorageFormat::kSqlite3) {
      throw InputError({file, 0, ""}, f == StorageFormat::kRos1
                                          ? "a ROS 1 bag inside a rosbag2 folder"
                                          : "not a bag: neither ROS 1, MCAP nor sqlite3");
    }
    if (format_ != StorageFormat::kUnknown && f != format_) {
      throw InputError({file, 0, ""},
                       std::string("is ") + StorageName(f) + ", the first file is " + StorageName(format_));
    }
    format_ = f;
    readers_.push_back(f == StorageFormat::kMcap ? OpenMcapStorage(file) : OpenSqliteStorage(file));
    for (const Bag2Topic& t : readers_.back()->Topics()) {
      auto same =
          std::find_if(topics_.begin(), topics_.end(), [&](const Bag2Topic& o) { return o.name == t.name; });
      if (same == topics_.end()) {
        topics_.push_back(t);
      } else if (same->type != t.type) {
        throw InputError({file, 0, ""},
                         "topic " + t.name + " is " + t.type + " here, " + same->type + " before");
      } else {
        same->messages += t.messages;
      }
    }
  }
  std::sort(topics_.begin(), topics_.end(),
            [](const Bag2Topic& a, const Bag2Topic& b) { return a.name < b.name; });
}

Bag2Reader::~Bag2Reader() = default;

long Bag2Reader::total_messages() const {
  long n = 0;
  for (const Bag2Topic& t : topics_) n += t.messages;
  return n;
}

void Bag2Reader::ForEach(const std::set<std::string>& topics,
                         const std::function<void(const Bag2Message&)>& on_message) {
  std::map<std::string, std::pair<const Bag2Topic*, long>> wanted;
  for (const Bag2Topic& t : topics_) {
    if (topics.empty() || topics.count(t.name)) wanted[t.name] = {&t, 0};
  }
  for (size_t i = 0; i < readers_.size(); ++i) {
    readers_[i]->ForEach(topics, [&](const StoredMessage& s) {
      const auto it = wanted.find(*s.topic);
      if (it == wanted.end()) return;
      Bag2Message m;
      m.topic = it->second.first;
      m.log_time_ns = s.log_time_ns;
      m.data = s.data;
      m.size = s.size;
      m.file = &files_[i];
      m.index = it->second.second++;
      on_message(m);
    });
    for (const std::string& w : readers_[i]->Warnings()) warnings_.push_back(w);
  }
}

}  // namespace twintag::rosbag2
