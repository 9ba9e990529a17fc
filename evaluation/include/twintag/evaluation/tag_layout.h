#pragma once
// A surveyed tag database against a known layout of the same tags (a
// calibration board's, or a factory's drawings): a rigid fit of the tag
// centres, then how far each centre and each tag's normal lies from it.

#include <Eigen/Geometry>
#include <map>
#include <vector>

#include "twintag/tagdb/tag_database.h"

namespace twintag::evaluation {

struct TagLayoutError {
  int id = 0;
  double centre_m = 0.0;    // After the rigid fit.
  double normal_deg = 0.0;  // The tag's z axis against the layout's, through the fit.
};

enum class TagLayoutStatus { kScored, kTooFewTags };

struct TagLayoutScore {
  TagLayoutStatus status = TagLayoutStatus::kTooFewTags;
  int layout_tags = 0;
  int matched = 0;                 // In both.
  std::vector<int> missing;        // In the layout, not surveyed.
  std::vector<int> not_in_layout;  // Surveyed, not in the layout.
  Eigen::Isometry3d map_from_layout = Eigen::Isometry3d::Identity();
  double centre_rms_m = 0.0;
  double centre_max_m = 0.0;
  int worst_tag = -1;
  // The same fit with a scale: a camera whose focal length is off, or a
  // board printed at another size, shows here.
  double scale = 1.0;
  double centre_rms_scaled_m = 0.0;
  // The mean of the surveyed tags' normals against the mean of the layout's
  // (a board: its normal; tags on many faces: of little meaning).
  double board_normal_deg = 0.0;
  double normal_rms_deg = 0.0;
  double normal_max_deg = 0.0;
  std::vector<TagLayoutError> tags;  // Matched tags, by id.
};

// `layout_from_tag`: every tag of the layout in its own frame. At least
// three tags in both are needed (kTooFewTags otherwise).
TagLayoutScore ScoreAgainstLayout(const tagdb::TagDatabase& surveyed,
                                  const std::map<int, Eigen::Isometry3d>& layout_from_tag);

}  // namespace twintag::evaluation
