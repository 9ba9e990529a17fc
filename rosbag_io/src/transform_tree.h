#pragma once
// Every transform of a bag's /tf and /tf_static, with the lookups an import
// needs: static mounts and the odometry chain. tf2's semantics without tf2
// (so ROS 1 and ROS 2 bags share it, and the no-ROS build has it): a frame
// has one parent; a static edge holds at every time; a dynamic edge is
// interpolated between its two nearest stamps (translation linear, rotation
// slerp) and is unknown outside them; "latest" is the latest time every
// dynamic edge on the path knows. Private.

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "twintag/rosmsg/messages.h"

namespace twintag::rosbag_io {

// "/base_link" and "base_link" are one frame in tf2.
std::string StripSlash(const std::string& frame);

class TransformTree {
 public:
  void Add(const rosmsg::TransformStamped& transform, bool is_static);
  bool empty() const { return edges_.empty(); }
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
  struct Sample {
    double t = 0.0;
    Eigen::Vector3d translation;
    Eigen::Quaterniond rotation;
  };
  struct Edge {
    std::string parent;
    bool is_static = false;
    std::vector<Sample> samples;  // Sorted by t; one for a static edge.
  };
  // The frames from `frame` up to its root, `frame` first.
  std::vector<std::string> Ancestors(const std::string& frame) const;
  // parent_from_child of one edge at t (nullopt for latest-only lookups is
  // not used: t is always given).
  std::optional<Eigen::Isometry3d> EdgeAt(const Edge& edge, double t) const;
  // The path's edges (children) from source up to the common ancestor and
  // from target up to it; false with *why if there is none.
  bool Path(const std::string& target, const std::string& source, std::vector<std::string>* up_from_source,
            std::vector<std::string>* up_from_target, std::string* why) const;
  std::optional<Eigen::Isometry3d> Compose(const std::vector<std::string>& up_from_source,
                                           const std::vector<std::string>& up_from_target, double t) const;

  std::map<std::string, Edge> edges_;  // By child frame.
};

}  // namespace twintag::rosbag_io
