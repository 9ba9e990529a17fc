#pragma once
// AprilTag families and their printed bitmaps, without exposing the C
// library's headers.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

// The C library's family type (apriltag.h), declared so its header stays out.
struct apriltag_family;

namespace twintag::tagdb {

class TagFamily {
 public:
  // Known names: tag36h11, tag25h9, tag16h5, tagStandard41h12, and
  // tag36h11b2 (tag36h11 with a 2-cell black border, as on Kalibr's
  // aprilgrids). Throws
  // std::invalid_argument for others.
  static std::unique_ptr<TagFamily> Create(const std::string& name);
  static std::vector<std::string> KnownNames();
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  const std::string& name() const { return name_; }
  int num_codes() const;
  int width_at_border() const;  // Cells across the outer black border.
  int total_width() const;      // Cells across the bitmap, with the white ring.
  int border_cells() const;     // Width of the black border in cells (1; tag36h11b2: 2).

  // The library's own bitmap (apriltag_to_image), row 0 at the top,
  // total_width x total_width values of 0 (black) or 255 (white).
  std::vector<uint8_t> Bitmap(int id) const;

  // The library's family, for the detector.
  apriltag_family* native() const { return family_; }

 private:
  TagFamily(std::string name, apriltag_family* family, void (*destroy)(apriltag_family*));
  std::string name_;
  apriltag_family* family_;
  void (*destroy_)(apriltag_family*);
  int border_cells_ = 1;
};

// Corners of a tag of edge `size_m` in the tag frame (x right, y up, z out of
// the face), in the detector's order: left-bottom, right-bottom, right-top,
// left-top.
std::array<Eigen::Vector3d, 4> TagCornersInTag(double size_m);

}  // namespace twintag::tagdb
