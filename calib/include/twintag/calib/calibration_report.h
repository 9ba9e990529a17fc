#pragma once
// What a calibration leaves for the engineer to check: per-view residuals
// (CSV), where the corners fell in the image (PNG), the figures (JSON).

#include <string>
#include <vector>

#include "twintag/calib/board_views.h"
#include "twintag/calib/camera_calibration.h"

namespace twintag::calib {

// `dir` is created; every file is written atomically.
void WriteCalibrationReport(const std::string& dir, const std::vector<BoardView>& views,
                            const CameraCalibrationSummary& summary);

// The image frame with every used corner as a dot coloured by its residual
// (green under 0.2 px, yellow under 0.5, red above) and rejected views' corners
// as grey crosses; bare areas are where the distortion is extrapolated.
void WriteCoveragePicture(const std::string& png_path, const std::vector<BoardView>& views,
                          const CameraCalibrationSummary& summary);

}  // namespace twintag::calib
