#pragma once
// OpenCV drawing on a map image; private to the report module so OpenCV
// stays out of its public headers.

#include <opencv2/core.hpp>

#include "twintag/report/map_picture.h"

namespace twintag::report {

class MapCanvas {
 public:
  MapCanvas(const mapping::OccupancyGrid& grid, int max_side_px);

  cv::Point ToPixel(double x_m, double y_m) const;
  void DrawPath(const std::vector<TimedPose2>& path, const cv::Scalar& color, int thickness);
  void DrawParticles(const std::vector<localization::Particle>& particles, const cv::Scalar& color);
  void DrawPose(const Pose2& pose, const cv::Scalar& color);
  void DrawTags(const tagdb::TagDatabase& tags);
  void DrawCaption(const std::string& text);
  static void DrawCaptionOn(cv::Mat& image, const std::string& text);
  void DrawLayers(const MapLayers& layers);

  const cv::Mat& image() const { return image_; }

 private:
  const mapping::OccupancyGrid& grid_;
  double scale_ = 1.0;  // Pixels per cell.
  cv::Mat image_;
};

// BGR colours used everywhere, so every picture reads the same.
inline const cv::Scalar kTruthColor(60, 160, 60);
inline const cv::Scalar kEstimateColor(200, 110, 30);
inline const cv::Scalar kParticleColor(40, 40, 220);
inline const cv::Scalar kTagColor(20, 140, 230);

}  // namespace twintag::report
