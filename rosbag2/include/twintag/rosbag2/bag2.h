#pragma once
// rosbag2 recordings as `ros2 bag record` leaves them: a folder with
// metadata.yaml and one or more storage files (split bags), or a lone .mcap
// or .db3. The storage is found from each file's content, never its name.
// Messages stay serialized (CDR); decoding is twintag::rosmsg's.

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace twintag::rosbag2 {

enum class StorageFormat { kUnknown, kRos1, kMcap, kSqlite3 };
// From the file's first bytes: "#ROSBAG V2.0", MCAP's magic, "SQLite format 3".
StorageFormat DetectStorageFormat(const std::string& file);
const char* StorageName(StorageFormat format);  // "ros1", "mcap", "sqlite3"

struct QosProfile {
  enum class Reliability { kReliable, kBestEffort } reliability = Reliability::kReliable;
  enum class Durability { kVolatile, kTransientLocal } durability = Durability::kVolatile;
};

struct Bag2Topic {
  std::string name;
  std::string type;  // ROS 2 spelling: sensor_msgs/msg/LaserScan.
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;  // As stored (a YAML text).
  std::string type_hash;             // RIHS01_..., Iron and later; may be empty.
  long messages = 0;
};

struct Bag2Message {
  const Bag2Topic* topic = nullptr;
  int64_t log_time_ns = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
  const std::string* file = nullptr;  // The storage file it came from.
  long index = 0;                     // Position on its topic.
};

class StorageReader;

class Bag2Reader {
 public:
  // A folder (metadata.yaml read when present, never required), a .mcap or
  // a .db3. Throws InputError naming the path for anything else, and for a
  // metadata.yaml that lists a file that is not there.
  explicit Bag2Reader(const std::string& path);
  ~Bag2Reader();

  const std::vector<Bag2Topic>& topics() const { return topics_; }
  const std::vector<std::string>& files() const { return files_; }
  StorageFormat format() const { return format_; }
  long total_messages() const;

  // The messages of `topics` (all if empty), file after file, each file in
  // its storage order (rosbag2 writes in arrival order). Throws InputError
  // naming the file and the record for damaged storage.
  void ForEach(const std::set<std::string>& topics,
               const std::function<void(const Bag2Message&)>& on_message);

  // What reading found that the user should know (a recording cut short).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::vector<std::string> files_;
  StorageFormat format_ = StorageFormat::kUnknown;
  std::vector<Bag2Topic> topics_;
  std::vector<std::unique_ptr<StorageReader>> readers_;
  std::vector<std::string> warnings_;
};

}  // namespace twintag::rosbag2
