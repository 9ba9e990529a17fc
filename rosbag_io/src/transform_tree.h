#pragma once
// Every transform of a bag's /tf and /tf_static in one tf2 buffer, with the
// lookups an import needs: static mounts and the odometry chain. Private.

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>

namespace tf2 {
class BufferCore;
}

namespace twintag::rosbag_io {

// "/base_link" and "base_link" are one frame in tf2.
std::string StripSlash(const std::string& frame);

class TransformTree {
 public:
  explicit TransformTree(double cache_s);
  ~TransformTree();
  TransformTree(const TransformTree&) = delete;
  TransformTree& operator=(const TransformTree&) = delete;

  void Add(const geometry_msgs::TransformStamped& transform, bool is_static);

  bool empty() const { return parent_of_.empty(); }
  std::string FrameList() const;  // "base_link, laser, odom" for messages.

  // target_from_source from the latest data (for mounts); nullopt with the
  // reason when the frames are not connected.
  std::optional<Eigen::Isometry3d> Latest(const std::string& target, const std::string& source,
                                          std::string* why) const;
  // target_from_source at time t (interpolated); nullopt outside the data.
  std::optional<Eigen::Isometry3d> At(const std::string& target, const std::string& source, double t) const;

  // The stamps of every dynamic transform on the chain from `descendant` up
  // to `ancestor`; empty with *why if `ancestor` is not above it.
  std::vector<double> ChainStamps(const std::string& ancestor, const std::string& descendant,
                                  std::string* why) const;

 private:
  std::unique_ptr<tf2::BufferCore> buffer_;
  std::map<std::string, std::string> parent_of_;             // child -> parent
  std::map<std::string, std::vector<double>> dynamic_stamps_;  // child -> stamps of /tf edges
};

}  // namespace twintag::rosbag_io
