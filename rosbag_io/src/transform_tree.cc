#include "transform_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace twintag::rosbag_io {

std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

void TransformTree::Add(const rosmsg::TransformStamped& transform, bool is_static) {
  const std::string child = StripSlash(transform.child_frame_id);
  const std::string parent = StripSlash(transform.header.frame_id);
  if (child.empty() || parent.empty() || child == parent) return;
  const auto& tr = transform.transform;
  Sample s;
  s.t = transform.header.stamp.Seconds();
  s.translation = Eigen::Vector3d(tr.translation.x, tr.translation.y, tr.translation.z);
  s.rotation = Eigen::Quaterniond(tr.rotation.w, tr.rotation.x, tr.rotation.y, tr.rotation.z);
  if (!(s.rotation.norm() > 0.0) || !s.translation.allFinite()) return;  // tf2 refuses these too.
  s.rotation.normalize();
  Edge& edge = edges_[child];
  edge.parent = parent;
  if (is_static) {
    edge.is_static = true;
    edge.samples = {s};
    return;
  }
  if (edge.is_static) return;  // A static edge is not overridden by /tf.
  auto at = std::lower_bound(edge.samples.begin(), edge.samples.end(), s.t,
                             [](const Sample& a, double t) { return a.t < t; });
  if (at != edge.samples.end() && at->t == s.t) return;  // tf2 keeps the first of repeated data.
  edge.samples.insert(at, s);
}

std::string TransformTree::FrameList() const {
  std::set<std::string> frames;
  for (const auto& [child, edge] : edges_) {
    frames.insert(child);
    frames.insert(edge.parent);
  }
  std::string out;
  for (const std::string& f : frames) out += (out.empty() ? "" : ", ") + f;
  return out.empty() ? "no frames" : out;
}

std::vector<std::string> TransformTree::Ancestors(const std::string& frame) const {
  std::vector<std::string> out = {frame};
  for (auto it = edges_.find(frame); it != edges_.end() && out.size() <= edges_.size() + 1;
       it = edges_.find(it->second.parent)) {
    out.push_back(it->second.parent);
  }
  return out;
}

bool TransformTree::Path(const std::string& target, const std::string& source,
                         std::vector<std::string>* up_source, std::vector<std::string>* up_target,
                         std::string* why) const {
  const std::vector<std::string> a = Ancestors(source), b = Ancestors(target);
  for (size_t i = 0; i < a.size(); ++i) {
    const auto j = std::find(b.begin(), b.end(), a[i]);
    if (j == b.end()) continue;
    up_source->assign(a.begin(), a.begin() + static_cast<long>(i));
    up_target->assign(b.begin(), j);
    return true;
  }
  if (why != nullptr) {
    *why = "\"" + target + "\" and \"" + source + "\" are not connected (frames: " + FrameList() + ")";
  }
  return false;
}

std::optional<Eigen::Isometry3d> TransformTree::EdgeAt(const Edge& edge, double t) const {
  const std::vector<Sample>& s = edge.samples;
  const Sample* value = nullptr;
  Sample blended;
  if (edge.is_static) {
    value = &s.front();
  } else {
    auto hi = std::lower_bound(s.begin(), s.end(), t, [](const Sample& a, double x) { return a.t < x; });
    if (hi == s.end()) return std::nullopt;  // After the data.
    if (hi->t == t) {
      value = &*hi;
    } else if (hi == s.begin()) {
      return std::nullopt;  // Before the data.
    } else {
      const Sample& lo = *(hi - 1);
      const double ratio = (t - lo.t) / (hi->t - lo.t);
      blended.translation = lo.translation + ratio * (hi->translation - lo.translation);
      blended.rotation = lo.rotation.slerp(ratio, hi->rotation);
      value = &blended;
    }
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = value->translation;
  out.linear() = value->rotation.toRotationMatrix();
  return out;
}

std::optional<Eigen::Isometry3d> TransformTree::Compose(const std::vector<std::string>& up_source,
                                                        const std::vector<std::string>& up_target,
                                                        double t) const {
  // root_from_source and root_from_target, then target_from_source.
  Eigen::Isometry3d root_from_source = Eigen::Isometry3d::Identity(),
                    root_from_target = Eigen::Isometry3d::Identity();
  for (const std::string& child : up_source) {
    const auto e = EdgeAt(edges_.at(child), t);
    if (!e) return std::nullopt;
    root_from_source = *e * root_from_source;
  }
  for (const std::string& child : up_target) {
    const auto e = EdgeAt(edges_.at(child), t);
    if (!e) return std::nullopt;
    root_from_target = *e * root_from_target;
  }
  if (up_target.empty()) return root_from_source;
  return root_from_target.inverse() * root_from_source;
}

std::optional<Eigen::Isometry3d> TransformTree::Latest(const std::string& target, const std::string& source,
                                                       std::string* why) const {
  const std::string to = StripSlash(target), from = StripSlash(source);
  if (to == from) return Eigen::Isometry3d::Identity();
  std::vector<std::string> up_source, up_target;
  if (!Path(to, from, &up_source, &up_target, why)) return std::nullopt;
  double latest = std::numeric_limits<double>::infinity();
  for (const auto* chain : {&up_source, &up_target}) {
    for (const std::string& child : *chain) {
      const Edge& e = edges_.at(child);
      if (!e.is_static) latest = std::min(latest, e.samples.back().t);
    }
  }
  const auto out = Compose(up_source, up_target, std::isinf(latest) ? 0.0 : latest);
  if (!out && why != nullptr)
    *why = "no time at which every transform from " + to + " to " + from + " is known";
  return out;
}

std::optional<Eigen::Isometry3d> TransformTree::At(const std::string& target, const std::string& source,
                                                   double t) const {
  const std::string to = StripSlash(target), from = StripSlash(source);
  if (to == from) return Eigen::Isometry3d::Identity();
  std::vector<std::string> up_source, up_target;
  if (!Path(to, from, &up_source, &up_target, nullptr)) return std::nullopt;
  return Compose(up_source, up_target, t);
}

std::vector<double> TransformTree::ChainStamps(const std::string& ancestor, const std::string& descendant,
                                               std::string* why) const {
  std::vector<double> stamps;
  std::string frame = StripSlash(descendant);
  const std::string top = StripSlash(ancestor);
  for (size_t depth = 0; frame != top; ++depth) {
    const auto edge = edges_.find(frame);
    if (edge == edges_.end() || depth > edges_.size()) {
      *why = "no transform chain " + top + " -> " + StripSlash(descendant) +
             " in /tf (frames: " + FrameList() + ")";
      return {};
    }
    if (!edge->second.is_static) {
      for (const Sample& s : edge->second.samples) stamps.push_back(s.t);
    }
    frame = edge->second.parent;
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  if (stamps.empty())
    *why = "the chain " + top + " -> " + StripSlash(descendant) + " has no moving transform in /tf";
  return stamps;
}

}  // namespace twintag::rosbag_io
