#pragma once
// The aprilgrid's corners found in each image: detection with the grid's
// family, our sub-pixel corners, each corner tied to its point on the board.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_detector.h"
#include "twintag/common/camera_model.h"

namespace twintag::calib {

struct BoardCorner {
  int tag_id = 0;
  int corner = 0;         // 0..3, detector order.
  Eigen::Vector2d pixel;  // OpenCV pixel convention.
  Eigen::Vector3d point_in_grid;
};

struct BoardView {
  std::string file;
  int width = 0, height = 0;
  int tags_found = 0;    // Tags of this grid (others are ignored).
  int from_grid = 0;     // Of tags_found, found by the grid's prediction.
  int foreign_tags = 0;  // Decoded ids the grid does not have.
  std::vector<BoardCorner> corners;
};

struct BoardDetectionOptions {
  BoardDetectorOptions board;
  int threads = 0;  // 0: all cores.
  bool progress = false;
  std::string Check() const;
};

// Every image in `files`, in order; throws InputError naming an image that
// does not decode or whose size differs from the first one's.
std::vector<BoardView> DetectBoardViews(const std::vector<std::string>& files, const AprilGrid& grid,
                                        const BoardDetectionOptions& options);

// One image's board tags as corners on the board.
BoardView ToBoardView(const BoardDetection& detection, const AprilGrid& grid);

}  // namespace twintag::calib
