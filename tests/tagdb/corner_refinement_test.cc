// Our sub-pixel corner refinement on exactly rendered squares: an 8-cell black
// border square with random inner cells and a white ring, drawn with 16 x 16
// box-filtered samples per pixel under a known homography.

#include "twintag/tagdb/corner_refinement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace twintag::tagdb {
namespace {

constexpr double kMaxRmsPx = 0.05;  // Issue 4's target for our corners.
constexpr int kSupersamples = 16;

struct SyntheticTag {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;
  std::array<Eigen::Vector2d, 4> corners_px;  // Detector order.
};

// Tag square [-4, 4]^2 cells (black border ring 1 cell, random 6 x 6 inside),
// white ring to +-5 cells, grey (128) beyond; `pixel_from_tag` a homography.
SyntheticTag Render(const Eigen::Matrix3d& pixel_from_tag, int width, int height, double blur_px,
                    std::mt19937_64& rng, double white = 230.0) {
  std::uniform_int_distribution<int> bit(0, 1);
  int cells[6][6];
  for (auto& row : cells)
    for (int& c : row) c = bit(rng);
  const Eigen::Matrix3d tag_from_pixel = pixel_from_tag.inverse();
  auto albedo = [&](double tx, double ty) {
    const double ax = std::abs(tx), ay = std::abs(ty);
    if (ax > 5.0 || ay > 5.0) return 128.0;
    if (ax > 4.0 || ay > 4.0) return white;
    if (ax > 3.0 || ay > 3.0) return 25.0;
    return cells[static_cast<int>(ty + 3.0)][static_cast<int>(tx + 3.0)] ? white : 25.0;
  };
  std::vector<double> image(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum = 0.0;
      for (int j = 0; j < kSupersamples; ++j) {
        for (int i = 0; i < kSupersamples; ++i) {
          const Eigen::Vector3d t = tag_from_pixel * Eigen::Vector3d(x - 0.5 + (i + 0.5) / kSupersamples,
                                                                     y - 0.5 + (j + 0.5) / kSupersamples, 1.0);
          sum += albedo(t.x() / t.z(), t.y() / t.z());
        }
      }
      image[static_cast<size_t>(y) * width + x] = sum / (kSupersamples * kSupersamples);
    }
  }
  if (blur_px > 0.0) {  // Separable Gaussian.
    const int r = static_cast<int>(std::ceil(3 * blur_px));
    std::vector<double> kernel(2 * r + 1);
    double total = 0.0;
    for (int k = -r; k <= r; ++k) total += kernel[k + r] = std::exp(-0.5 * k * k / (blur_px * blur_px));
    for (double& k : kernel) k /= total;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> out(image.size());
      for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
          double v = 0.0;
          for (int k = -r; k <= r; ++k) {
            const int xx = pass == 0 ? std::clamp(x + k, 0, width - 1) : x;
            const int yy = pass == 1 ? std::clamp(y + k, 0, height - 1) : y;
            v += kernel[k + r] * image[static_cast<size_t>(yy) * width + xx];
          }
          out[static_cast<size_t>(y) * width + x] = v;
        }
      }
      image.swap(out);
    }
  }
  SyntheticTag tag;
  tag.width = width;
  tag.height = height;
  for (double v : image) tag.pixels.push_back(static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)));
  // Left-bottom, right-bottom, right-top, left-top with tag y up = image y down.
  const std::array<Eigen::Vector2d, 4> in_tag{{{-4, 4}, {4, 4}, {4, -4}, {-4, -4}}};
  for (int k = 0; k < 4; ++k) tag.corners_px[k] = (pixel_from_tag * in_tag[k].homogeneous()).hnormalized();
  return tag;
}

Eigen::Matrix3d RandomHomography(double cell_px, std::mt19937_64& rng, int width, int height) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), tilt(-3e-3, 3e-3), shift(-0.5, 0.5);
  const double a = angle(rng);
  Eigen::Matrix3d h;
  h << cell_px * std::cos(a), -cell_px * std::sin(a), width / 2.0 + shift(rng),  //
      cell_px * std::sin(a), cell_px * std::cos(a), height / 2.0 + shift(rng),    //
      tilt(rng) * cell_px / 6.0, tilt(rng) * cell_px / 6.0, 1.0;
  return h;
}

TEST(CornerRefinement, ReachesFiveHundredthsOfAPixelOnExactSquares) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> start_error(0.0, 0.25);
  for (const double cell_px : {5.0, 8.0, 14.0}) {
    for (const double blur : {0.0, 0.8}) {
     for (const double white : {230.0, 320.0}) {
      double sum_sq = 0.0, start_sq = 0.0;
      int count = 0;
      for (int trial = 0; trial < 6; ++trial) {
        const int size = static_cast<int>(12 * cell_px) + 16;
        const SyntheticTag tag = Render(RandomHomography(cell_px, rng, size, size), size, size, blur, rng, white);
        std::array<Eigen::Vector2d, 4> corners = tag.corners_px;
        for (auto& c : corners) c += Eigen::Vector2d(start_error(rng), start_error(rng));
        for (int k = 0; k < 4; ++k) start_sq += (corners[k] - tag.corners_px[k]).squaredNorm();
        const CornerRefinementSummary summary = RefineTagCorners(
            tag.pixels.data(), tag.width, tag.height, tag.width, CameraModel(), CornerRefinementOptions(), &corners);
        if (white > 255.0) {  // Clipped: left as detected.
          EXPECT_EQ(summary.status, CornerRefinementStatus::kTooFewEdgePoints);
          continue;
        }
        ASSERT_EQ(summary.status, CornerRefinementStatus::kRefined) << "cell " << cell_px << " px";
        for (int k = 0; k < 4; ++k) {
          sum_sq += (corners[k] - tag.corners_px[k]).squaredNorm();
          ++count;
        }
      }
      if (count == 0) continue;
      const double rms = std::sqrt(sum_sq / count);
      std::printf("cell %.0f px, blur %.1f px, white %.0f: start %.3f px RMS, refined %.4f px RMS\n", cell_px, blur, white,
                  std::sqrt(start_sq / count), rms);
      EXPECT_LT(rms, kMaxRmsPx) << "cell " << cell_px << " px, blur " << blur;
     }
    }
  }
}

}  // namespace
}  // namespace twintag::tagdb
