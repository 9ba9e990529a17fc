#pragma once
// A dataset as the ROS messages an export writes, in time order, under the
// usual names (bag_export.h lists them). One owner for what each message
// holds, whichever bag format it goes into. Private.

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/rosmsg/messages.h"

namespace twintag::rosbag_io {

using OutMessage = std::variant<rosmsg::LaserScan, rosmsg::Odometry, rosmsg::TFMessage, rosmsg::Image,
                                rosmsg::CompressedImage, rosmsg::CameraInfo>;

struct OutTopic {
  std::string name;
  std::string type;  // ROS 2 spelling.
  bool latched = false;
};

struct OutEvent {
  int topic = 0;  // Index into Topics().
  double t = 0.0;
  OutMessage message;
};

class DatasetMessages {
 public:
  // Throws InputError for a dataset that cannot be exported (times before 0,
  // no messages).
  DatasetMessages(const Dataset& dataset, const std::string& dataset_dir, bool compressed_images);

  const std::vector<OutTopic>& topics() const { return topics_; }
  size_t size() const { return events_.size() + 1; }  // With /tf_static.
  double start_s() const { return start_s_; }
  double end_s() const { return end_s_; }
  // Each message in time order, /tf_static first; images are read (and
  // checked) as they come.
  void ForEach(const std::function<void(const OutEvent&)>& on_message) const;

 private:
  struct Event {
    double t = 0.0;
    int stream = 0;  // 0 odometry, 1 scan, 2 image, 3 ground truth.
    size_t index = 0;
  };
  int TopicIndex(const std::string& name) const;

  const Dataset& d_;
  bool compressed_images_;
  std::vector<OutTopic> topics_;
  std::vector<Event> events_;
  double start_s_ = 0.0, end_s_ = 0.0;
  float scan_time_ = 0.0f;
};

}  // namespace twintag::rosbag_io
