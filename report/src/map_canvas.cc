#include "map_canvas.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::report {

MapCanvas::MapCanvas(const mapping::OccupancyGrid& grid, int max_side_px) : grid_(grid) {
  const int side = std::max(1, std::max(grid.width(), grid.height()));
  scale_ = std::clamp(static_cast<double>(max_side_px) / side, 0.25, 8.0);
  cv::Mat cells(grid.height(), grid.width(), CV_8UC3);
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      const int8_t v = grid.at(col, row);
      const uint8_t g = v < 0 ? 205 : (v > 50 ? 30 : 255);
      cells.at<cv::Vec3b>(grid.height() - 1 - row, col) = cv::Vec3b(g, g, g);
    }
  }
  cv::resize(cells, image_, cv::Size(), scale_, scale_, scale_ >= 1.0 ? cv::INTER_NEAREST : cv::INTER_AREA);
}

cv::Point MapCanvas::ToPixel(double x_m, double y_m) const {
  const Eigen::Vector2d local = grid_.origin().inverse() * Eigen::Vector2d(x_m, y_m);
  return cv::Point(static_cast<int>(std::lround(local.x() / grid_.resolution() * scale_)),
                   static_cast<int>(std::lround((grid_.height() - local.y() / grid_.resolution()) * scale_)));
}

void MapCanvas::DrawPath(const std::vector<TimedPose2>& path, const cv::Scalar& color, int thickness) {
  for (size_t i = 1; i < path.size(); ++i) {
    // A jump (kidnap, relocalization) is not a path segment.
    if ((path[i].pose.translation() - path[i - 1].pose.translation()).norm() > 1.0) continue;
    cv::line(image_, ToPixel(path[i - 1].pose.x, path[i - 1].pose.y), ToPixel(path[i].pose.x, path[i].pose.y),
             color, thickness, cv::LINE_AA);
  }
}

void MapCanvas::DrawParticles(const std::vector<localization::Particle>& particles, const cv::Scalar& color) {
  const double arrow_px = std::max(4.0, 0.15 / grid_.resolution() * scale_);
  for (const localization::Particle& p : particles) {
    const cv::Point c = ToPixel(p.map_from_base.x, p.map_from_base.y);
    const cv::Point tip(c.x + static_cast<int>(arrow_px * std::cos(p.map_from_base.yaw)),
                        c.y - static_cast<int>(arrow_px * std::sin(p.map_from_base.yaw)));
    cv::line(image_, c, tip, color, 1, cv::LINE_AA);
    cv::circle(image_, c, 1, color, cv::FILLED);
  }
}

void MapCanvas::DrawPose(const Pose2& pose, const cv::Scalar& color) {
  const double length_px = std::max(10.0, 0.5 / grid_.resolution() * scale_);
  const cv::Point c = ToPixel(pose.x, pose.y);
  const cv::Point tip(c.x + static_cast<int>(length_px * std::cos(pose.yaw)),
                      c.y - static_cast<int>(length_px * std::sin(pose.yaw)));
  cv::circle(image_, c, std::max(3, static_cast<int>(length_px / 4)), color, 2, cv::LINE_AA);
  cv::arrowedLine(image_, c, tip, color, 2, cv::LINE_AA, 0, 0.3);
}

void MapCanvas::DrawTags(const tagdb::TagDatabase& tags) {
  for (const auto& [a, b] : tags.pairs) {
    const tagdb::TagRecord* ta = tags.Find(a);
    const tagdb::TagRecord* tb = tags.Find(b);
    if (!ta || !tb) continue;
    cv::line(image_, ToPixel(ta->map_from_tag.translation().x(), ta->map_from_tag.translation().y()),
             ToPixel(tb->map_from_tag.translation().x(), tb->map_from_tag.translation().y()), kTagColor, 3,
             cv::LINE_AA);
  }
  for (const tagdb::TagRecord& t : tags.tags) {
    const Eigen::Vector3d p = t.map_from_tag.translation();
    const Eigen::Vector3d normal = t.map_from_tag.linear().col(2);
    const cv::Point c = ToPixel(p.x(), p.y());
    cv::circle(image_, c, 4, kTagColor, cv::FILLED, cv::LINE_AA);
    // The label goes on the free-space side (along the face normal).
    const cv::Point label = ToPixel(p.x() + 0.5 * normal.x(), p.y() + 0.5 * normal.y());
    cv::putText(image_, std::to_string(t.id), label - cv::Point(8, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                kTagColor, 1, cv::LINE_AA);
  }
}

void MapCanvas::DrawCaption(const std::string& text) { DrawCaptionOn(image_, text); }

void MapCanvas::DrawCaptionOn(cv::Mat& image, const std::string& text) {
  if (text.empty()) return;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.55, 1, &baseline);
  cv::rectangle(image, cv::Point(0, 0), cv::Point(size.width + 12, size.height + 14),
                cv::Scalar(255, 255, 255), cv::FILLED);
  cv::putText(image, text, cv::Point(6, size.height + 6), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0),
              1, cv::LINE_AA);
}

void MapCanvas::DrawLayers(const MapLayers& layers) {
  if (layers.tags) DrawTags(*layers.tags);
  DrawPath(layers.truth_path, kTruthColor, 2);
  DrawPath(layers.estimated_path, kEstimateColor, 1);
  DrawParticles(layers.particles, kParticleColor);
  if (layers.truth_pose) DrawPose(*layers.truth_pose, kTruthColor);
  if (layers.estimated_pose) DrawPose(*layers.estimated_pose, kEstimateColor);
  DrawCaption(layers.caption);
}

namespace {

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw JobError("cannot encode a PNG picture");
  return png;
}

cv::Mat Render(const MapLayers& layers) {
  if (!layers.grid) throw JobError("map picture without a map");
  if (!layers.zoom_to_particles || (layers.particles.empty() && !layers.truth_pose)) {
    MapCanvas canvas(*layers.grid, layers.max_side_px);
    canvas.DrawLayers(layers);
    return canvas.image();
  }
  // Draw at full detail, then cut out the square around what matters.
  MapCanvas canvas(*layers.grid, 4 * layers.max_side_px);
  MapLayers without_caption = layers;
  without_caption.caption.clear();
  canvas.DrawLayers(without_caption);
  Eigen::AlignedBox2d box;
  for (const localization::Particle& p : layers.particles) box.extend(p.map_from_base.translation());
  if (layers.truth_pose) box.extend(layers.truth_pose->translation());
  if (layers.estimated_pose) box.extend(layers.estimated_pose->translation());
  const double half = std::max(layers.min_view_m, box.sizes().maxCoeff() + 2.0) / 2.0;
  const Eigen::Vector2d c = box.center();
  const cv::Point a = canvas.ToPixel(c.x() - half, c.y() + half);
  const cv::Point b = canvas.ToPixel(c.x() + half, c.y() - half);
  const cv::Rect view = cv::Rect(a, b) & cv::Rect(0, 0, canvas.image().cols, canvas.image().rows);
  if (view.width < 2 || view.height < 2) return canvas.image();
  cv::Mat zoomed;
  const double s = static_cast<double>(layers.max_side_px) / std::max(view.width, view.height);
  cv::resize(canvas.image()(view), zoomed, cv::Size(), s, s, cv::INTER_AREA);
  MapCanvas::DrawCaptionOn(zoomed, layers.caption);
  return zoomed;
}

}  // namespace

std::vector<unsigned char> RenderMapPng(const MapLayers& layers) { return EncodePng(Render(layers)); }

std::vector<unsigned char> RenderMapPanelPng(const std::vector<MapLayers>& panels, int columns) {
  if (panels.empty() || columns < 1) throw JobError("a picture panel needs pictures and columns >= 1");
  std::vector<cv::Mat> images;
  images.reserve(panels.size());
  for (const MapLayers& p : panels) images.push_back(Render(p));
  const int w = images.front().cols, h = images.front().rows, gap = 6;
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  cv::Mat panel(rows * h + (rows - 1) * gap, cols * w + (cols - 1) * gap, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    cv::Mat resized;
    cv::resize(images[i], resized, cv::Size(w, h));
    resized.copyTo(panel(cv::Rect((i % cols) * (w + gap), (i / cols) * (h + gap), w, h)));
  }
  return EncodePng(panel);
}

void WriteBytesAtomically(const std::string& path, const std::vector<unsigned char>& bytes) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace twintag::report
