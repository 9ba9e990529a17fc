#pragma once
// `twintag survey`: every AprilTag detection of a recording, placed with the
// camera poses of the map builder's trajectory, bundle-adjusted into a tag
// database with covariances, observation counts, reprojection RMS and the
// pairs usable for dual-tag start-up.

#include <string>
#include <utility>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/tagdb/bundle_adjustment.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/image_detection.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::tagdb {

// Two tags are a pair when on the same planar face: normals within
// max_angle_deg, each centre within max_offset_m of the other's plane, and
// centres at most max_distance_m apart. Each tag pairs with its nearest
// such neighbour; pairs are listed once, smaller id first.
struct PairOptions {
  double max_distance_m = 1.0;
  double max_angle_deg = 10.0;
  double max_offset_m = 0.05;
  double min_distance_m = 0.15;  // Closer than this is useless for the dual-tag method.
  std::string Check() const;
};
std::vector<std::pair<int, int>> FindPairs(const std::vector<TagRecord>& tags, const PairOptions& options);

struct SurveyOptions {
  DetectorOptions detector;
  BundleAdjustmentOptions bundle;
  PairOptions pairs;
  // A user's pairs file (twintag-pairs) replacing the discovered pairs, for
  // the face prior and the output; empty = discover them.
  std::string pairs_file;
  // Refine the robot poses and/or the camera mounting with the tags (before
  // the face prior, which then uses the refined cameras).
  CameraRefinementOptions cameras;
  // Re-solve the tags of each pair jointly with a coplanar-face prior.
  bool face_prior = true;
  FaceAdjustmentOptions faces;
  double warn_rms_px = 3.0;     // A tag fitted worse than this is named in a warning.
  int min_detections = 2;       // A tag seen fewer times is left out, with a named warning.
  double ambiguity_deg = 15.0;  // IPPE solutions within this agree (resolving the mirror ambiguity).
  // An image between trajectory poses further apart than this is not used:
  // the gap is a piece of the recording the map builder kept apart.
  double max_pose_gap_s = 1.0;
  int threads = 0;  // Detection threads; 0 = all cores.
  bool progress = true;
  std::string Check() const;
};

struct SurveySummary {
  int images = 0;
  int images_unreadable = 0;
  int images_outside_trajectory = 0;
  int detections = 0;
  int detections_used = 0;
  int detections_rejected = 0;
  int tags = 0;
  int tags_left_out = 0;
  int pairs = 0;
  int faces = 0;           // Groups of paired tags given the face prior...
  int faces_adjusted = 0;  // ...and those that kept it (the rest are named in warnings).
  double rms_px = 0.0;
  CameraRefinementSummary cameras;  // ran = false unless asked for.
  int worst_tag = -1;
  double worst_tag_rms_px = 0.0;
  double bundle_seconds = 0.0;
  double seconds = 0.0;
  std::vector<std::string> warnings;
};

struct SurveyResult {
  TagDatabase database;
  SurveySummary summary;
};

// `map_from_base` is the map builder's trajectory (one pose per scan).
// Throws InputError (no camera or tags block, unknown family, a trajectory
// covering no image) or JobError (no tag could be surveyed).
SurveyResult RunSurvey(const Dataset& dataset, const std::vector<TimedPose3>& map_from_base,
                       const SurveyOptions& options);

// The same on detections found elsewhere (a calibration board's detector),
// one ImageDetections per image of the dataset, in its order; the summary's
// seconds leave out that detection.
SurveyResult RunSurvey(const Dataset& dataset, const std::vector<TimedPose3>& map_from_base,
                       const SurveyOptions& options, const std::vector<ImageDetections>& detections);

}  // namespace twintag::tagdb
