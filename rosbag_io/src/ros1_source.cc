#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "bag_preflight.h"
#include "checked_instantiate.h"
#include "message_source.h"
#include "twintag/common/errors.h"
#include "twintag/ros_msgs/ros1_conversion.h"

namespace twintag::rosbag_io {

namespace {

namespace fs = std::filesystem;

// librosbag reports a damaged chunk or record while iterating: bad input.
template <typename F>
auto BagErrorsAsInput(const std::string& bag, F&& read) {
  try {
    return read();
  } catch (const ros::Exception& e) {
    throw InputError({bag, 0, ""}, std::string("damaged bag: ") + e.what());
  } catch (const std::length_error& e) {  // A record length no bag can have.
    throw InputError({bag, 0, ""}, std::string("damaged bag: ") + e.what());
  }
}

template <template <typename> class Message>
auto Decode(const rosbag::MessageInstance& m, const char* type) {
  const auto message = InstantiateChecked<Message>(m);
  if (!message) throw InputError({"", 0, ""}, "topic " + m.getTopic() + ": not a " + type);
  return ros_msgs::FromRos1(*message);
}

class Ros1Source : public MessageSource {
 public:
  explicit Ros1Source(const std::string& path) : path_(path) {
    if (!fs::is_regular_file(path)) throw InputError({path, 0, ""}, "cannot open file");
    CheckBagRecordLengths(path);
    try {
      bag_.open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagUnindexedException&) {
      throw InputError({path, 0, ""},
                       "the bag has no index (a recording cut short?): `rosbag reindex` repairs it");
    } catch (const ros::Exception& e) {
      throw InputError({path, 0, ""}, std::string("not a readable ROS 1 bag: ") + e.what());
    }
  }

  std::vector<BagTopic> Topics() override {
    return BagErrorsAsInput(path_, [&] {
      std::map<std::string, std::string> type_of;
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        auto [it, inserted] = type_of.emplace(c->topic, c->datatype);
        if (!inserted && it->second != c->datatype) {
          throw InputError({path_, 0, ""},
                           "topic " + c->topic + " carries two types: " + it->second + " and " + c->datatype);
        }
      }
      std::vector<BagTopic> topics;
      for (const auto& [topic, type] : type_of) {
        rosbag::View one(bag_, rosbag::TopicQuery(topic));
        topics.push_back({topic, type, static_cast<long>(one.size()), ""});
      }
      return topics;
    });
  }

  long MessageCount(const std::map<std::string, MessageKind>& topics) override {
    return BagErrorsAsInput(path_, [&] {
      rosbag::View view(bag_, rosbag::TopicQuery(Names(topics)));
      return static_cast<long>(view.size());
    });
  }

  void Read(const std::map<std::string, MessageKind>& topics,
            const std::function<void(SourceMessage&)>& on_message) override {
    BagErrorsAsInput(path_, [&] {
      rosbag::View view(bag_, rosbag::TopicQuery(Names(topics)));
      std::map<std::string, long> index;
      for (const rosbag::MessageInstance& m : view) {
        const std::string& topic = m.getTopic();
        SourceMessage s;
        const auto kind = topics.find(topic);
        s.topic = &kind->first;
        s.record_time = ros_msgs::FromRos1(m.getTime());
        s.index = index[topic]++;
        try {
          switch (kind->second) {
            case MessageKind::kLaserScan:
              s.message = Decode<sensor_msgs::LaserScan_>(m, "sensor_msgs/LaserScan");
              break;
            case MessageKind::kOdometry:
              s.message = Decode<nav_msgs::Odometry_>(m, "nav_msgs/Odometry");
              break;
            case MessageKind::kTf:
              s.message = Decode<tf2_msgs::TFMessage_>(m, "tf2_msgs/TFMessage");
              break;
            case MessageKind::kImage:
              s.message = Decode<sensor_msgs::Image_>(m, "sensor_msgs/Image");
              break;
            case MessageKind::kCompressedImage:
              s.message = Decode<sensor_msgs::CompressedImage_>(m, "sensor_msgs/CompressedImage");
              break;
            case MessageKind::kCameraInfo:
              s.message = Decode<sensor_msgs::CameraInfo_>(m, "sensor_msgs/CameraInfo");
              break;
          }
          on_message(s);
        } catch (const InputError& e) {
          throw InputError({path_, 0, e.location().field}, e.bare_message());
        } catch (const ros::Exception& e) {  // A message whose bytes do not deserialise.
          throw InputError({path_, 0, ""}, "topic " + topic + ": unreadable message: " + e.what());
        }
      }
      return 0;
    });
  }

  std::string FormatName() const override { return "ROS 1 bag"; }

 private:
  static std::vector<std::string> Names(const std::map<std::string, MessageKind>& topics) {
    std::vector<std::string> names;
    for (const auto& [name, kind] : topics) names.push_back(name);
    return names;
  }

  std::string path_;
  rosbag::Bag bag_;
};

}  // namespace

std::unique_ptr<MessageSource> OpenRos1Source(const std::string& path) {
  return std::make_unique<Ros1Source>(path);
}

}  // namespace twintag::rosbag_io
