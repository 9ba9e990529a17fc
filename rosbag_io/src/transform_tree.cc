#include "transform_tree.h"

#include <console_bridge/console.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>

#include <algorithm>

namespace twintag::rosbag_io {

namespace {

Eigen::Isometry3d ToEigen(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  out.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return out;
}

}  // namespace

std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

TransformTree::TransformTree(double cache_s)
    : buffer_(std::make_unique<tf2::BufferCore>(ros::Duration(std::max(cache_s, 10.0)))) {
  // tf2 reports repeated and out-of-order data through console_bridge; an
  // import counts what it cannot use instead of printing thousands of lines.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
}

TransformTree::~TransformTree() = default;

void TransformTree::Add(const geometry_msgs::TransformStamped& transform, bool is_static) {
  const std::string child = StripSlash(transform.child_frame_id);
  const std::string parent = StripSlash(transform.header.frame_id);
  if (child.empty() || parent.empty() || child == parent) return;
  buffer_->setTransform(transform, "bag", is_static);
  parent_of_[child] = parent;
  if (!is_static) dynamic_stamps_[child].push_back(transform.header.stamp.toSec());
}

std::string TransformTree::FrameList() const {
  std::set<std::string> frames;
  for (const auto& [child, parent] : parent_of_) {
    frames.insert(child);
    frames.insert(parent);
  }
  std::string out;
  for (const std::string& f : frames) out += (out.empty() ? "" : ", ") + f;
  return out.empty() ? "no frames" : out;
}

std::optional<Eigen::Isometry3d> TransformTree::Latest(const std::string& target, const std::string& source,
                                                       std::string* why) const {
  if (StripSlash(target) == StripSlash(source)) return Eigen::Isometry3d::Identity();
  try {
    return ToEigen(buffer_->lookupTransform(StripSlash(target), StripSlash(source), ros::Time(0)).transform);
  } catch (const tf2::TransformException& e) {
    *why = e.what();
    return std::nullopt;
  }
}

std::optional<Eigen::Isometry3d> TransformTree::At(const std::string& target, const std::string& source,
                                                   double t) const {
  try {
    return ToEigen(buffer_->lookupTransform(StripSlash(target), StripSlash(source), ros::Time(t)).transform);
  } catch (const tf2::TransformException&) {
    return std::nullopt;
  }
}

std::vector<double> TransformTree::ChainStamps(const std::string& ancestor, const std::string& descendant,
                                               std::string* why) const {
  std::vector<double> stamps;
  std::string frame = StripSlash(descendant);
  const std::string top = StripSlash(ancestor);
  for (size_t depth = 0; frame != top; ++depth) {
    const auto parent = parent_of_.find(frame);
    if (parent == parent_of_.end() || depth > parent_of_.size()) {
      *why = "no transform chain " + top + " -> " + StripSlash(descendant) + " in /tf (frames: " + FrameList() +
             ")";
      return {};
    }
    if (const auto d = dynamic_stamps_.find(frame); d != dynamic_stamps_.end()) {
      stamps.insert(stamps.end(), d->second.begin(), d->second.end());
    }
    frame = parent->second;
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  if (stamps.empty()) *why = "the chain " + top + " -> " + StripSlash(descendant) + " has no moving transform in /tf";
  return stamps;
}

}  // namespace twintag::rosbag_io
