#pragma once
// The mounting file `twintag calibrate extrinsics` writes (extrinsics.yaml):
// base_from_camera in a dataset's convention with its 1-sigma, the board's
// target_from_grid and the fit's figures. `twintag survey --extrinsics`
// reads the mounting back.

#include <Eigen/Geometry>
#include <string>

#include "twintag/calib/hand_eye.h"

namespace twintag::calib {

// Atomic.
void WriteMountingFile(const std::string& path, const HandEyeSummary& summary);

// base_from_camera of a mounting file; the other keys are the fit's record
// and are accepted. InputError naming the file and key: a missing or bad
// base_from_camera, an unknown key.
Eigen::Isometry3d ReadBaseFromCamera(const std::string& path);

}  // namespace twintag::calib
