#pragma once
// One storage file of a rosbag2 recording. Private to the module.

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "twintag/rosbag2/bag2.h"

namespace twintag::rosbag2 {

struct StoredMessage {
  const std::string* topic = nullptr;
  int64_t log_time_ns = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

class StorageReader {
 public:
  virtual ~StorageReader() = default;
  virtual std::vector<Bag2Topic> Topics() = 0;  // With their message counts.
  // The messages of `topics` (all if empty); a storage may also hand over
  // others (MCAP's chunks hold every topic), which the caller skips.
  virtual void ForEach(const std::set<std::string>& topics,
                       const std::function<void(const StoredMessage&)>& on_message) = 0;
  virtual std::vector<std::string> Warnings() const { return {}; }
};

std::unique_ptr<StorageReader> OpenMcapStorage(const std::string& path);
std::unique_ptr<StorageReader> OpenSqliteStorage(const std::string& path);

}  // namespace twintag::rosbag2
