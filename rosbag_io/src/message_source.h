#pragma once
// Where an import's messages come from: a ROS 1 bag (librosbag) or a
// rosbag2 recording (MCAP or sqlite3, CDR). Either way the import sees
// twintag::rosmsg's plain messages, so a ROS 2 message gives the dataset the
// same message gives in a ROS 1 bag, byte for byte. Private.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "twintag/rosbag_io/bag_import.h"
#include "twintag/rosmsg/messages.h"

namespace twintag::rosbag_io {

enum class MessageKind { kLaserScan, kOdometry, kTf, kImage, kCompressedImage, kCameraInfo };

using AnyMessage = std::variant<rosmsg::LaserScan, rosmsg::Odometry, rosmsg::TFMessage, rosmsg::Image,
                                rosmsg::CompressedImage, rosmsg::CameraInfo>;

struct SourceMessage {
  const std::string* topic = nullptr;
  rosmsg::Time record_time;  // When the recorder got it (for messages without a stamp).
  long index = 0;            // Position on its topic.
  AnyMessage message;
};

class MessageSource {
 public:
  virtual ~MessageSource() = default;
  // Every topic with its type as the bag spells it and its message count.
  virtual std::vector<BagTopic> Topics() = 0;
  virtual long MessageCount(const std::map<std::string, MessageKind>& topics) = 0;
  // The messages of `topics`, decoded as their kind, in the bag's order.
  // Throws InputError naming the storage file, the topic and the message.
  virtual void Read(const std::map<std::string, MessageKind>& topics,
                    const std::function<void(SourceMessage&)>& on_message) = 0;
  virtual std::vector<std::string> Warnings() const { return {}; }
  virtual std::string FormatName() const = 0;  // "ROS 1 bag", "rosbag2 (mcap)", ...
};

// A ROS 1 bag, a rosbag2 folder, a .mcap or a .db3, found from the content.
// InputError for anything else, and for a ROS 1 bag in a build without ROS.
std::unique_ptr<MessageSource> OpenMessageSource(const std::string& path);

std::unique_ptr<MessageSource> OpenRos2Source(const std::string& path);
#ifdef TWINTAG_WITH_ROS
std::unique_ptr<MessageSource> OpenRos1Source(const std::string& path);
#endif

}  // namespace twintag::rosbag_io
