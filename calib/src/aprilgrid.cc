#include "twintag/calib/aprilgrid.h"

#include <cmath>

#include "twintag/common/config.h"
#include "twintag/common/errors.h"

namespace twintag::calib {

std::string AprilGrid::Check() const {
  if (cols < 1 || rows < 1) return "tagCols and tagRows must be >= 1";
  if (cols * rows > 587) return "tag36h11 has 587 codes: the grid has more tags";
  if (!(tag_size_m > 0.0) || !std::isfinite(tag_size_m)) return "tagSize must be > 0";
  if (!(spacing_ratio > 0.0) || !std::isfinite(spacing_ratio)) return "tagSpacing must be > 0";
  return "";
}

Eigen::Vector3d AprilGrid::CornerInGrid(int tag_id, int corner) const {
  const double pitch = tag_size_m * (1.0 + spacing_ratio);
  const int row = tag_id / cols, col = tag_id % cols;
  const double x = col * pitch + ((corner == 1 || corner == 2) ? tag_size_m : 0.0);
  const double y = row * pitch + ((corner == 2 || corner == 3) ? tag_size_m : 0.0);
  return Eigen::Vector3d(x, y, 0.0);
}

AprilGrid ReadAprilGrid(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  const std::string type = root.GetString("target_type");
  if (type != "aprilgrid") {
    root.Fail("target_type", "'" + type + "' is not supported (only Kalibr's 'aprilgrid')");
  }
  AprilGrid grid;
  grid.cols = root.GetInt("tagCols");
  grid.rows = root.GetInt("tagRows");
  grid.tag_size_m = root.GetDouble("tagSize");
  grid.spacing_ratio = root.GetDouble("tagSpacing");
  root.CheckAllKeysUsed();
  if (const std::string why = grid.Check(); !why.empty()) throw InputError({path, 0, ""}, why);
  return grid;
}

}  // namespace twintag::calib
