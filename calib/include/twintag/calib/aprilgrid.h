#pragma once
// A Kalibr aprilgrid: tagRows x tagCols tag36h11 tags with a 2-cell black
// border (family tag36h11b2), edge tagSize, gaps tagSpacing * tagSize, ids
// row by row from tag 0. The grid frame is Kalibr's: origin at corner 0 of
// tag 0, x along the rows of ids, y up the columns, z out of the board.

#include <Eigen/Core>
#include <string>

namespace twintag::calib {

struct AprilGrid {
  int cols = 6;
  int rows = 6;
  double tag_size_m = 0.088;   // Outer black square, edge to edge.
  double spacing_ratio = 0.3;  // Gap between tags / tag_size_m.
  std::string family = "tag36h11b2";

  std::string Check() const;  // Empty if valid, else the reason.
  int num_tags() const { return cols * rows; }
  bool HasTag(int tag_id) const { return tag_id >= 0 && tag_id < num_tags(); }
  // Corner k (detector order: left-bottom, right-bottom, right-top,
  // left-top) of a tag, in the grid frame.
  Eigen::Vector3d CornerInGrid(int tag_id, int corner) const;
  // Kalibr's corner id: tag_id * 4 + corner.
  static int CornerId(int tag_id, int corner) { return tag_id * 4 + corner; }
};

// Kalibr's target file: target_type: aprilgrid, tagCols, tagRows, tagSize,
// tagSpacing (other keys are errors; a checkerboard is refused by name).
// Throws InputError naming the file and key.
AprilGrid ReadAprilGrid(const std::string& path);

}  // namespace twintag::calib
