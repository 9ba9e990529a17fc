#pragma once
// Rendered views of one tag pair for calibrating and checking the tag
// measurement model: the simulator's camera (C920, its blur, exposure and
// noise) at 1-9 m from a pair on a panel, from straight on to steep angles,
// with our detector and corners. Used by bench/tag-model and
// tests/localization/measurement_model_test.cc.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/common/pose2.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::bench {

struct TagPairViewOptions {
  std::vector<double> distances_m = {1, 2, 3, 4, 5, 6, 7, 8, 9};  // Camera to the pair's midpoint.
  std::vector<double> view_angles_deg = {0, 20, 40, 55};          // From the panel's normal, either side.
  int views_per_cell = 6;
  double max_yaw_rate_radps = 0.3;  // Motion blur of a robot turning up to this fast.
  double tag_size_m = 0.16;
  double pair_spacing_m = 0.6;
  double tag_height_m = 0.6;  // The camera sits at 0.45 m.
  uint64_t seed = 1;
  std::string Check() const;
};

// One pair view: where the robot truly was and what the detector found.
struct TagPairView {
  double distance_m = 0.0;  // Nominal, of the cell.
  double view_angle_deg = 0.0;
  Pose2 map_from_base;
  double yaw_rate_radps = 0.0;                  // Of the robot while the image was exposed (motion blur).
  std::vector<tagdb::TagDetection> detections;  // Of the pair's ids only.
};

struct TagPairViews {
  CameraModel camera;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  tagdb::TagDatabase database;  // The pair's true map poses.
  std::vector<TagPairView> views;
};

TagPairViews RenderTagPairViews(const TagPairViewOptions& options);

// Every view's dual fix under `model` against the truth, by nominal distance.
struct DualFixConsistency {
  int fixes = 0;
  double nees_sum = 0.0;  // Of (x, y, yaw): 3 per fix when consistent.
  double position_sq_sum_m2 = 0.0;
  double MeanNees() const { return fixes ? nees_sum / fixes : 0.0; }
  double PositionRms() const { return fixes ? std::sqrt(position_sq_sum_m2 / fixes) : 0.0; }
};
std::map<double, DualFixConsistency> ScoreDualFixes(const TagPairViews& views,
                                                    const localization::TagMeasurementModel& model,
                                                    double default_size_m);

}  // namespace twintag::bench
