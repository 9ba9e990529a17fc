#include <rosbag/bag.h>

#include <algorithm>
#include <filesystem>

#include "bag_writers.h"
#include "dataset_messages.h"
#include "twintag/common/errors.h"
#include "twintag/common/progress.h"
#include "twintag/ros_msgs/ros1_conversion.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {

namespace fs = std::filesystem;

namespace {

// rosbag refuses a record time of 0; a header stamp of 0 is kept as is.
ros::Time RecordTime(double t) { return std::max(ros::Time(t), ros::TIME_MIN); }

class Ros1Writer {
 public:
  Ros1Writer(const std::string& path, BagCompression compression) {
    bag_.open(path, rosbag::bagmode::Write);
    if (compression == BagCompression::kLz4) bag_.setCompression(rosbag::compression::LZ4);
    if (compression == BagCompression::kBz2) bag_.setCompression(rosbag::compression::BZ2);
  }
  template <typename M>
  void Write(const std::string& topic, double t, const M& message, bool latched) {
    if (latched) {
      auto header = boost::make_shared<ros::M_string>();
      // A given connection header is stored as is: it must carry the type too.
      (*header)["callerid"] = "/twintag_export";
      (*header)["latching"] = "1";
      (*header)["topic"] = topic;
      (*header)["type"] = ros::message_traits::DataType<M>::value();
      (*header)["md5sum"] = ros::message_traits::MD5Sum<M>::value();
      (*header)["message_definition"] = ros::message_traits::Definition<M>::value();
      bag_.write(topic, RecordTime(t), message, header);
    } else {
      bag_.write(topic, RecordTime(t), message);
    }
  }
  void Close() { bag_.close(); }

 private:
  rosbag::Bag bag_;
};

// Deletes the partial bag unless the export completed.
struct PartialFile {
  std::string path;
  bool keep = false;
  ~PartialFile() {
    if (!keep) {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  }
};

}  // namespace

RosbagExportSummary ExportRos1(const std::string& dataset_dir, const std::string& bag_path,
                               const RosbagExportOptions& options) {
  const Dataset d = Dataset::Load(dataset_dir);
  if (fs::exists(bag_path) && !options.overwrite) {
    throw InputError({bag_path, 0, ""}, "already exists (use --overwrite to replace it)");
  }
  const DatasetMessages messages(d, dataset_dir, options.compressed_images);
  PartialFile partial{bag_path + ".partial"};
  RosbagExportSummary summary;
  for (const OutTopic& t : messages.topics()) summary.topics.push_back({t.name, rosmsg::Ros1Name(t.type), 0});
  try {
    Ros1Writer bag(partial.path, options.compression);
    Progress progress("export", static_cast<long>(messages.size()), options.progress);
    long done = 0;
    messages.ForEach([&](const OutEvent& e) {
      const OutTopic& topic = messages.topics()[e.topic];
      std::visit([&](const auto& m) { bag.Write(topic.name, e.t, ros_msgs::ToRos1(m), topic.latched); },
                 e.message);
      ++summary.topics[e.topic].messages;
      progress.Update(++done);
    });
    progress.Finish();
    bag.Close();
  } catch (const rosbag::BagException& e) {
    throw JobError("cannot write " + bag_path + ": " + e.what());
  }
  summary.topics.erase(std::remove_if(summary.topics.begin(), summary.topics.end(),
                                      [](const RosbagExportSummary::Topic& t) { return t.messages == 0; }),
                       summary.topics.end());
  summary.start_s = messages.start_s();
  summary.end_s = messages.end_s();
  std::error_code error;
  fs::rename(partial.path, bag_path, error);
  if (error) throw JobError("cannot move the bag into place at " + bag_path + ": " + error.message());
  partial.keep = true;
  summary.bytes = static_cast<long>(fs::file_size(bag_path));
  summary.files = {bag_path};
  return summary;
}

}  // namespace twintag::rosbag_io
