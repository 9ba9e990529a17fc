#include "topic_selection.h"

#include <algorithm>

#include "twintag/common/errors.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {

namespace {

std::vector<std::string> OfType(const std::vector<BagTopic>& topics, const std::string& type) {
  std::vector<std::string> out;
  for (const BagTopic& t : topics) {
    if (t.type == type) out.push_back(t.topic);
  }
  return out;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::string ListAll(const std::vector<BagTopic>& topics) {
  std::string out;
  for (const BagTopic& t : topics) out += (out.empty() ? "" : ", ") + t.topic + " (" + t.type + ")";
  return out.empty() ? "the bag has no topics" : "the bag has " + out;
}

const BagTopic* Find(const std::vector<BagTopic>& topics, const std::string& name) {
  for (const BagTopic& t : topics) {
    if (t.topic == name) return &t;
  }
  return nullptr;
}

// The named topic, checked against the allowed types.
const BagTopic& Named(const std::vector<BagTopic>& topics, const std::string& name,
                      const std::vector<std::string>& types, const std::string& flag,
                      const std::string& bag) {
  const BagTopic* t = Find(topics, name);
  if (t == nullptr) throw InputError({bag, 0, flag}, "no topic " + name + " (" + ListAll(topics) + ")");
  for (const std::string& type : types) {
    if (t->type == type) return *t;
  }
  throw InputError({bag, 0, flag}, "topic " + name + " is " + t->type + ", expected " + Join(types));
}

}  // namespace

bool IsTfType(const std::string& bag_type) {
  const std::string type = rosmsg::Ros1Name(bag_type);
  return type == "tf2_msgs/TFMessage" || type == "tf/tfMessage";
}

TopicChoice ChooseTopics(const std::vector<BagTopic>& bag_topics, const RosbagImportOptions& options,
                         const std::string& bag) {
  // ROS 2 spells sensor_msgs/msg/LaserScan: one name per type from here on.
  std::vector<BagTopic> topics = bag_topics;
  for (BagTopic& t : topics) t.type = rosmsg::Ros1Name(t.type);
  TopicChoice choice;
  if (!options.scan_topic.empty()) {
    choice.scan = Named(topics, options.scan_topic, {kLaserScanType}, "--scan-topic", bag).topic;
  } else {
    const auto scans = OfType(topics, kLaserScanType);
    if (scans.empty()) {
      throw InputError({bag, 0, ""}, "no sensor_msgs/LaserScan topic (" + ListAll(topics) + ")");
    }
    if (scans.size() > 1) {
      throw InputError({bag, 0, "--scan-topic"}, std::to_string(scans.size()) + " LaserScan topics (" +
                                                     Join(scans) + "): choose one with --scan-topic");
    }
    choice.scan = scans.front();
  }

  if (!options.groundtruth_topic.empty()) {
    choice.groundtruth =
        Named(topics, options.groundtruth_topic, {kOdometryType}, "--groundtruth-topic", bag).topic;
  } else if (const BagTopic* t = Find(topics, kDefaultGroundTruthTopic);
             t != nullptr && t->type == kOdometryType) {
    choice.groundtruth = t->topic;
  }

  if (!options.odom_topic.empty()) {
    choice.odometry = Named(topics, options.odom_topic, {kOdometryType}, "--odom-topic", bag).topic;
    if (choice.odometry == choice.groundtruth) choice.groundtruth.clear();
  } else if (options.odom_frame.empty()) {
    auto odometry = OfType(topics, kOdometryType);
    odometry.erase(std::remove(odometry.begin(), odometry.end(), choice.groundtruth), odometry.end());
    if (odometry.size() > 1) {
      throw InputError({bag, 0, "--odom-topic"},
                       std::to_string(odometry.size()) + " Odometry topics (" + Join(odometry) +
                           "): choose one with --odom-topic, or --odom-frame for the tf chain");
    }
    if (odometry.size() == 1) choice.odometry = odometry.front();
  }

  for (const BagTopic& t : topics) {
    if (IsTfType(t.type) && (t.topic == "/tf" || t.topic == "/tf_static")) choice.tf.push_back(t.topic);
  }

  if (options.no_images) return choice;
  if (!options.image_topic.empty()) {
    const BagTopic& t =
        Named(topics, options.image_topic, {kImageType, kCompressedImageType}, "--image-topic", bag);
    choice.image = t.topic;
    choice.image_compressed = t.type == kCompressedImageType;
  } else {
    const auto raw = OfType(topics, kImageType);
    const auto compressed = OfType(topics, kCompressedImageType);
    // image_transport records both X and X/compressed: the raw one is exact.
    const auto& pick = raw.empty() ? compressed : raw;
    if (pick.size() > 1) {
      throw InputError({bag, 0, "--image-topic"}, std::to_string(pick.size()) + " image topics (" +
                                                      Join(pick) +
                                                      "): choose one with --image-topic, or --no-images");
    }
    if (pick.size() == 1) {
      choice.image = pick.front();
      choice.image_compressed = raw.empty();
    }
  }
  if (choice.image.empty()) return choice;

  if (!options.camera_info_topic.empty()) {
    choice.camera_info =
        Named(topics, options.camera_info_topic, {kCameraInfoType}, "--camera-info-topic", bag).topic;
  } else if (options.camera_yaml.empty()) {
    const auto infos = OfType(topics, kCameraInfoType);
    // The image's own namespace first: /camera/image_raw[/compressed] -> /camera/camera_info.
    std::string base = choice.image;
    if (choice.image_compressed && base.size() > 11 &&
        base.compare(base.size() - 11, 11, "/compressed") == 0) {
      base.resize(base.size() - 11);
    }
    const std::string sibling = base.substr(0, base.rfind('/')) + "/camera_info";
    if (Find(topics, sibling) != nullptr && Find(topics, sibling)->type == kCameraInfoType) {
      choice.camera_info = sibling;
    } else if (infos.size() == 1) {
      choice.camera_info = infos.front();
    } else if (infos.empty()) {
      throw InputError({bag, 0, "--camera-yaml"},
                       "images on " + choice.image +
                           " but no sensor_msgs/CameraInfo topic: give the intrinsics with --camera-yaml, or "
                           "--no-images");
    } else {
      throw InputError({bag, 0, "--camera-info-topic"}, std::to_string(infos.size()) +
                                                            " CameraInfo topics (" + Join(infos) +
                                                            "): choose one with --camera-info-topic");
    }
  }
  return choice;
}

}  // namespace twintag::rosbag_io
