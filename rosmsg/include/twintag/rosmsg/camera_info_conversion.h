#pragma once
// sensor_msgs/CameraInfo <-> CameraModel (plumb_bob).

#include <string>

#include "twintag/common/camera_model.h"
#include "twintag/rosmsg/messages.h"

namespace twintag::rosmsg {

// Sets *why (and returns a default model) for what a CameraModel cannot hold:
// no calibration (K zero), a distortion model other than plumb_bob (a
// rational_polynomial with k4..k6 = 0 is plumb_bob exactly), binning or a ROI.
CameraModel CameraFromInfo(const CameraInfo& info, std::string* why);

void CameraToInfo(const CameraModel& camera, CameraInfo* info);

}  // namespace twintag::rosmsg
