#pragma once
// What a calibration leaves for the engineer to check: per-view residuals
// (CSV), where the corners fell in the image (PNG), the figures (JSON).

#include <string>
#include <vector>

#include "twintag/calib/board_views.h"
#include "twintag/calib/camera_calibration.h"

namespace twintag::calib {

// Which of the grid's tags the calibrated camera says were in view (all
// four corners at least `margin_px` inside the image) and were not found.
struct ViewCoverage {
  int tags_in_view = 0;
  bool whole_board_in_view = false;
  std::vector<int> missed_tags;
};
ViewCoverage CheckViewCoverage(const BoardView& view, const AprilGrid& grid, const CameraModel& camera,
                               const Eigen::Isometry3d& camera_from_grid, double margin_px = 3.0);

// The same for view v of a calibration: its pose and camera; zero tags in
// view for a rejected view or a calibration that did not converge.
ViewCoverage CalibratedViewCoverage(const CameraCalibrationSummary& summary,
                                    const std::vector<BoardView>& views, const AprilGrid& grid, size_t v);
// "3 17 35": tag ids as a space-separated list.
std::string TagIdList(const std::vector<int>& ids);

// `dir` is created; every file is written atomically.
void WriteCalibrationReport(const std::string& dir, const std::vector<BoardView>& views,
                            const AprilGrid& grid, const CameraCalibrationSummary& summary);

// The image frame with every used corner as a dot coloured by its residual
// (green under 0.2 px, yellow under 0.5, red above) and rejected views' corners
// as grey crosses; bare areas are where the distortion is extrapolated.
void WriteCoveragePicture(const std::string& png_path, const std::vector<BoardView>& views,
                          const CameraCalibrationSummary& summary);

}  // namespace twintag::calib
