#include "twintag/rosmsg/camera_info_conversion.h"

namespace twintag::rosmsg {

CameraModel CameraFromInfo(const CameraInfo& info, std::string* why) {
  CameraModel camera;
  camera.width = static_cast<int>(info.width);
  camera.height = static_cast<int>(info.height);
  camera.name = info.header.frame_id.empty() ? "camera" : info.header.frame_id;
  camera.fx = info.k[0];
  camera.fy = info.k[4];
  camera.cx = info.k[2];
  camera.cy = info.k[5];
  if (camera.fx == 0.0 && camera.fy == 0.0) {
    *why = "K is zero: the camera is not calibrated (calibrate it, or give --camera-yaml)";
    return camera;
  }
  if (info.k[1] != 0.0) {
    *why = "K has skew " + std::to_string(info.k[1]) + " (plumb_bob intrinsics have none)";
    return camera;
  }
  if (info.binning_x > 1 || info.binning_y > 1) {
    *why = "binning " + std::to_string(info.binning_x) + " x " + std::to_string(info.binning_y) +
           " is not supported (record full-resolution images)";
    return camera;
  }
  if (info.roi.width != 0 && (info.roi.width != info.width || info.roi.height != info.height)) {
    *why = "a region of interest is not supported (record full images)";
    return camera;
  }
  const std::string& model = info.distortion_model;
  const std::vector<double>& d = info.d;
  const bool all_zero = [&] {
    for (double v : d) {
      if (v != 0.0) return false;
    }
    return true;
  }();
  if (model == "plumb_bob" || (model.empty() && all_zero)) {
    if (d.size() != 5 && d.size() != 4 && !d.empty()) {
      *why = "plumb_bob with " + std::to_string(d.size()) + " coefficients (expected 5)";
      return camera;
    }
  } else if (model == "rational_polynomial") {
    if (d.size() != 8) {
      *why = "rational_polynomial with " + std::to_string(d.size()) + " coefficients (expected 8)";
      return camera;
    }
    if (d[5] != 0.0 || d[6] != 0.0 || d[7] != 0.0) {
      *why = "distortion model rational_polynomial with non-zero k4..k6 is not supported (plumb_bob only)";
      return camera;
    }
  } else {
    *why = "distortion model '" + model + "' is not supported (plumb_bob only)";
    return camera;
  }
  for (size_t i = 0; i < 5 && i < d.size(); ++i) camera.distortion[i] = d[i];
  if (const std::string invalid = camera.Validate(); !invalid.empty()) *why = invalid;
  return camera;
}

void CameraToInfo(const CameraModel& camera, CameraInfo* info) {
  info->width = static_cast<uint32_t>(camera.width);
  info->height = static_cast<uint32_t>(camera.height);
  info->distortion_model = "plumb_bob";
  info->d.assign(camera.distortion.begin(), camera.distortion.end());
  info->k = {camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0};
  info->r = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info->p = {camera.fx, 0.0, camera.cx, 0.0, 0.0, camera.fy, camera.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
}

}  // namespace twintag::rosmsg
