#include "twintag/tagdb/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace twintag::tagdb {

namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
  int border_cells = 1;
};

#define TWINTAG_FAMILY(NAME)                                                                              \
  FamilyEntry {                                                                                           \
#NAME, []() -> apriltag_family_t* { return NAME##_create(); }, [](apriltag_family_t *                 \
                                                                      family) { NAME##_destroy(family); } \
  }

// Kalibr's aprilgrid tags: tag36h11's codes inside a black border two cells
// wide (10 cells across the border instead of 8). The library decodes any
// layout its family structure describes, so the variant is tag36h11 with
// every bit moved one cell inwards.
apriltag_family_t* CreateTag36h11Border2() {
  apriltag_family_t* family = tag36h11_create();
  constexpr int kExtraBorder = 1;
  family->width_at_border += 2 * kExtraBorder;
  family->total_width += 2 * kExtraBorder;
  for (uint32_t i = 0; i < family->nbits; ++i) {
    family->bit_x[i] += kExtraBorder;
    family->bit_y[i] += kExtraBorder;
  }
  std::free(family->name);
  family->name = strdup("tag36h11b2");
  return family;
}

const FamilyEntry kFamilies[] = {TWINTAG_FAMILY(tag36h11), TWINTAG_FAMILY(tag25h9), TWINTAG_FAMILY(tag16h5),
                                 TWINTAG_FAMILY(tagStandard41h12),
                                 FamilyEntry{"tag36h11b2", &CreateTag36h11Border2,
                                             [](apriltag_family_t* family) { tag36h11_destroy(family); }, 2}};
#undef TWINTAG_FAMILY

}  // namespace

std::unique_ptr<TagFamily> TagFamily::Create(const std::string& name) {
  for (const FamilyEntry& entry : kFamilies) {
    if (name == entry.name) {
      auto family = std::unique_ptr<TagFamily>(new TagFamily(name, entry.create(), entry.destroy));
      family->border_cells_ = entry.border_cells;
      return family;
    }
  }
  throw std::invalid_argument("unknown tag family '" + name + "'");
}

std::vector<std::string> TagFamily::KnownNames() {
  std::vector<std::string> names;
  for (const FamilyEntry& entry : kFamilies) names.emplace_back(entry.name);
  return names;
}

TagFamily::TagFamily(std::string name, apriltag_family* family, void (*destroy)(apriltag_family*))
    : name_(std::move(name)), family_(family), destroy_(destroy) {}

TagFamily::~TagFamily() { destroy_(family_); }

int TagFamily::num_codes() const { return static_cast<int>(family_->ncodes); }
int TagFamily::width_at_border() const { return family_->width_at_border; }
int TagFamily::total_width() const { return family_->total_width; }
int TagFamily::border_cells() const { return border_cells_; }

std::vector<uint8_t> TagFamily::Bitmap(int id) const {
  if (id < 0 || id >= num_codes()) {
    throw std::out_of_range("tag id " + std::to_string(id) + " is not in " + name_ + " (0.." +
                            std::to_string(num_codes() - 1) + ")");
  }
  image_u8_t* image = apriltag_to_image(family_, id);
  const int n = total_width();
  std::vector<uint8_t> bitmap(static_cast<size_t>(n) * n);
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) bitmap[row * n + col] = image->buf[row * image->stride + col];
  }
  image_u8_destroy(image);
  return bitmap;
}

std::array<Eigen::Vector3d, 4> TagCornersInTag(double size_m) {
  const double h = 0.5 * size_m;
  return {Eigen::Vector3d(-h, -h, 0.0), Eigen::Vector3d(h, -h, 0.0), Eigen::Vector3d(h, h, 0.0),
          Eigen::Vector3d(-h, h, 0.0)};
}

}  // namespace twintag::tagdb
