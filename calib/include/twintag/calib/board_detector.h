#pragma once
// Finds an aprilgrid's tags in one image. The AprilTag library misses many
// of a Kalibr grid's small tags (the grid's corner squares touch each tag's
// corners and, blurred, merge with its border, so the library's quad fit
// fails). Every tag the library does find fixes where its neighbours must
// be: each missing tag is predicted from a homography of the nearest found
// tags, its corners are located on the image, and it is kept only if the
// pattern inside matches the code that tag must carry. Library tags that
// disagree with their neighbours' prediction are dropped. Corners end on the
// X-junctions the grid's corner squares make with each tag (x_junction.h).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/x_junction.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/enum_names.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/gray_image.h"

namespace twintag::calib {

struct GridCompletionOptions {
  bool enabled = true;
  int neighbour_tags = 4;           // Found tags whose corners predict a missing one.
  int rounds = 3;                   // New tags predict their neighbours in the next round.
  double max_start_error_px = 2.0;  // Refined corners this far from the prediction are refused.
  // Cells of the black square (border + code) read wrongly. Another
  // tag36h11 code differs in at least 11 cells, paper in the 64 border ones.
  int max_wrong_cells = 6;
  double min_contrast_dn = 20.0;       // Between the code's black and white cells.
  double max_library_offset_px = 3.0;  // A library tag this far from its neighbours' prediction is dropped.
  std::string Check() const;
};

struct BoardDetectorOptions {
  tagdb::DetectorOptions detector;  // family is replaced by the grid's.
  GridCompletionOptions completion;
  // Every corner is finally placed on its X-junction with the grid's corner
  // square; the window radius follows the tag's cell size.
  bool x_junctions = true;
  // The border is 2 cells and the corner square 3; the Gaussian weight
  // (sigma = radius / 2) keeps the far pixels faint. 1.2 cells measured best
  // on the D435i frames with the saddle fit (docs/calibration.md).
  double x_junction_radius_cells = 1.2;
  XJunctionOptions x_junction{6.0};  // radius_px is the upper bound.
  std::string Check() const;
};

enum class BoardTagSource { kLibrary, kGrid };
inline constexpr EnumName<BoardTagSource> kBoardTagSourceNames[] = {
    {BoardTagSource::kLibrary, "library"},
    {BoardTagSource::kGrid, "grid"},
};
inline const char* BoardTagSourceName(BoardTagSource source) { return NameOf(kBoardTagSourceNames, source); }

struct BoardTag {
  tagdb::TagDetection detection;
  BoardTagSource source = BoardTagSource::kLibrary;
  int x_junction_corners = 0;  // Of the four, placed on their X-junction.
  // False for a corner that could not be placed (a tag found by the grid
  // from three junctions); such a corner is not used for calibration.
  std::array<bool, 4> corner_valid{true, true, true, true};
};

struct BoardDetection {
  std::vector<BoardTag> tags;  // Grid tags only, by id.
  int foreign_tags = 0;        // Decoded ids the grid does not have.
  int dropped_library_tags = 0;
};

class BoardDetector {
 public:
  // Throws std::invalid_argument for bad options or an invalid grid.
  BoardDetector(const AprilGrid& grid, const BoardDetectorOptions& options,
                const CameraModel& camera = CameraModel());
  ~BoardDetector();
  BoardDetector(const BoardDetector&) = delete;
  BoardDetector& operator=(const BoardDetector&) = delete;

  BoardDetection Detect(const tagdb::GrayImage& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twintag::calib
