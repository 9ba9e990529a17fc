#pragma once
// Detections to tag observations in base_link: IPPE per detection through the
// camera model, then base_from_camera; positions carry the measurement
// model's covariance.

#include <Eigen/Geometry>
#include <vector>

#include "twintag/common/camera_model.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {

// Tags the database does not know are measured at `default_size_m` (their
// ids reach the fix, which reports them); a detection IPPE cannot solve is
// dropped.
std::vector<TagObservation> MeasureTags(const std::vector<tagdb::TagDetection>& detections,
                                        const CameraModel& camera, const Eigen::Isometry3d& base_from_camera,
                                        const tagdb::TagDatabase& database, double default_size_m,
                                        const TagMeasurementModel& model);

}  // namespace twintag::localization
