#include <cstdio>
#include <filesystem>
#include <set>

#include "message_source.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/bag2.h"
#include "twintag/rosmsg/cdr_messages.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {

namespace {

class Ros2Source : public MessageSource {
 public:
  explicit Ros2Source(const std::string& path) : path_(path), bag_(path) {}

  std::vector<BagTopic> Topics() override {
    std::vector<BagTopic> out;
    for (const rosbag2::Bag2Topic& t : bag_.topics()) out.push_back({t.name, t.type, t.messages, ""});
    return out;
  }

  long MessageCount(const std::map<std::string, MessageKind>& topics) override {
    long n = 0;
    for (const rosbag2::Bag2Topic& t : bag_.topics()) n += topics.count(t.name) ? t.messages : 0;
    return n;
  }

  void Read(const std::map<std::string, MessageKind>& topics,
            const std::function<void(SourceMessage&)>& on_message) override {
    std::set<std::string> names;
    for (const auto& [name, kind] : topics) {
      names.insert(name);
      for (const rosbag2::Bag2Topic& t : bag_.topics()) {
        if (t.name == name && t.serialization_format != "cdr") {
          throw InputError({path_, 0, ""}, "topic " + name + " is serialized as '" + t.serialization_format +
                                               "' (twintag reads cdr, as every ROS 2 rmw writes)");
        }
      }
    }
    bag_.ForEach(names, [&](const rosbag2::Bag2Message& m) {
      SourceMessage s;
      s.topic = &m.topic->name;
      s.record_time = rosmsg::Time::FromNanoseconds(m.log_time_ns);
      s.index = m.index;
      try {
        switch (topics.at(m.topic->name)) {
          case MessageKind::kLaserScan:
            s.message = rosmsg::DecodeCdr<rosmsg::LaserScan>(m.data, m.size);
            break;
          case MessageKind::kOdometry:
            s.message = rosmsg::DecodeCdr<rosmsg::Odometry>(m.data, m.size);
            break;
          case MessageKind::kTf:
            s.message = rosmsg::DecodeCdr<rosmsg::TFMessage>(m.data, m.size);
            break;
          case MessageKind::kImage:
            s.message = rosmsg::DecodeCdr<rosmsg::Image>(m.data, m.size);
            break;
          case MessageKind::kCompressedImage:
            s.message = rosmsg::DecodeCdr<rosmsg::CompressedImage>(m.data, m.size);
            break;
          case MessageKind::kCameraInfo:
            s.message = rosmsg::DecodeCdr<rosmsg::CameraInfo>(m.data, m.size);
            break;
        }
      } catch (const rosmsg::CdrError& e) {
        char t[32];
        std::snprintf(t, sizeof(t), "%.6f", s.record_time.Seconds());
        throw InputError({*m.file, 0, ""}, "topic " + m.topic->name + ", message " + std::to_string(m.index) +
                                               " (t=" + t + "): does not decode as " + m.topic->type + ": " +
                                               e.what());
      }
      try {
        on_message(s);
      } catch (
          const InputError& e) {  // The import names the topic and message; the file is the storage file.
        throw InputError({*m.file, 0, e.location().field}, e.bare_message());
      }
    });
  }

  std::vector<std::string> Warnings() const override { return bag_.warnings(); }
  std::string FormatName() const override {
    return std::string("rosbag2 (") + rosbag2::StorageName(bag_.format()) + ", " +
           std::to_string(bag_.files().size()) + (bag_.files().size() == 1 ? " file)" : " files)");
  }

 private:
  std::string path_;
  rosbag2::Bag2Reader bag_;
};

}  // namespace

std::unique_ptr<MessageSource> OpenRos2Source(const std::string& path) {
  return std::make_unique<Ros2Source>(path);
}

std::unique_ptr<MessageSource> OpenMessageSource(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw InputError({path, 0, ""}, "cannot open file");
  if (fs::is_directory(path)) return OpenRos2Source(path);
  switch (rosbag2::DetectStorageFormat(path)) {
    case rosbag2::StorageFormat::kMcap:
    case rosbag2::StorageFormat::kSqlite3:
      return OpenRos2Source(path);
    case rosbag2::StorageFormat::kRos1:
#ifdef TWINTAG_WITH_ROS
      return OpenRos1Source(path);
#else
      throw InputError({path, 0, ""},
                       "a ROS 1 bag: this twintag was built without ROS 1 (TWINTAG_WITH_ROS=OFF); "
                       "ROS 2 bags (rosbag2 folders, .mcap, .db3) import without it");
#endif
    default:
      throw InputError({path, 0, ""},
                       "not a bag: neither a ROS 1 bag, an MCAP file, a rosbag2 sqlite3 "
                       "database nor a rosbag2 folder");
  }
}

}  // namespace twintag::rosbag_io
