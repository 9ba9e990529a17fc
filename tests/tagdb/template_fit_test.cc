// The whole-pattern corner fit on small, tilted, JPEG-compressed tag36h11
// tags rendered with 8 x 8 box samples per pixel, Gaussian blur and noise:
// the sizes (10-40 px) and compression of the NASA photos, where the truth is
// not known. The same images through the library's corners and our edge
// refinement, for comparison.

#include "twintag/tagdb/template_fit.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {
namespace {

constexpr int kSeed = 5;
constexpr int kTrials = 120;
constexpr double kMaxTiltDeg = 70.0;
constexpr int kJpegQuality = 70;
constexpr double kBlurPx = 0.7;
constexpr double kNoiseDn = 2.0;
constexpr double kMaxFitRmsPx = 0.10;    // Measured 0.06-0.08 (test output).
constexpr double kMaxFitCornerPx = 0.5;  // No fitted corner beyond.
constexpr int kImagePx = 160;
constexpr double kGradientStep = 1e-6;
constexpr double kGradientTolerance = 1e-5;
constexpr double kWrongPatternRmsFactor = 2.0;  // Measured 2.3-2.7 on a 20 px tag.

struct RenderedTag {
  cv::Mat gray;
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners_px;  // Detector order.
};

// A tag of 8 border cells whose shortest edge is about `edge_px`, turned by
// random yaw, pitch (up to kMaxTiltDeg) and roll, white beyond its ring.
RenderedTag Render(const TagFamily& family, double edge_px, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RenderedTag tag;
  tag.id = static_cast<int>(rng() % family.num_codes());
  const std::vector<uint8_t> bitmap = family.Bitmap(tag.id);
  const int cells = family.total_width();
  const double tilt = kMaxTiltDeg * M_PI / 180.0;
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(2.0 * M_PI * unit(rng), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd((2.0 * unit(rng) - 1.0) * tilt, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd((2.0 * unit(rng) - 1.0) * tilt, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const double focal = 500.0, cell_m = 0.01, depth = focal * 8.0 * cell_m / edge_px;
  Eigen::Matrix3d k;
  k << focal, 0, kImagePx / 2.0 + unit(rng) - 0.5, 0, focal, kImagePx / 2.0 + unit(rng) - 0.5, 0, 0, 1;
  Eigen::Matrix3d plane;
  plane << rotation.col(0) * cell_m, rotation.col(1) * cell_m, Eigen::Vector3d(0, 0, depth);
  const Eigen::Matrix3d pixel_from_tag = k * plane, tag_from_pixel = pixel_from_tag.inverse();
  constexpr int kSamples = 8;
  cv::Mat light(kImagePx, kImagePx, CV_64F);
  for (int y = 0; y < kImagePx; ++y) {
    for (int x = 0; x < kImagePx; ++x) {
      double sum = 0.0;
      for (int j = 0; j < kSamples; ++j) {
        for (int i = 0; i < kSamples; ++i) {
          const Eigen::Vector2d t = (tag_from_pixel * Eigen::Vector3d(x - 0.5 + (i + 0.5) / kSamples,
                                                                      y - 0.5 + (j + 0.5) / kSamples, 1.0))
                                        .hnormalized();
          const int c = static_cast<int>(std::floor(t.x() + 0.5 * cells));
          const int r = static_cast<int>(std::floor(t.y() + 0.5 * cells));
          const bool inside = c >= 0 && r >= 0 && c < cells && r < cells;
          sum += !inside || bitmap[r * cells + c] ? 215.0 : 30.0;
        }
      }
      light.at<double>(y, x) = sum / (kSamples * kSamples);
    }
  }
  cv::GaussianBlur(light, light, cv::Size(0, 0), kBlurPx);
  std::normal_distribution<double> noise(0.0, kNoiseDn);
  cv::Mat gray(kImagePx, kImagePx, CV_8U);
  for (int y = 0; y < kImagePx; ++y) {
    for (int x = 0; x < kImagePx; ++x)
      gray.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(light.at<double>(y, x) + noise(rng));
  }
  std::vector<uchar> jpeg;
  cv::imencode(".jpg", gray, jpeg, {cv::IMWRITE_JPEG_QUALITY, kJpegQuality});
  tag.gray = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
  const double b = 0.5 * family.width_at_border();
  const std::array<Eigen::Vector2d, 4> in_tag{{{-b, b}, {b, b}, {b, -b}, {-b, -b}}};
  for (int c = 0; c < 4; ++c) tag.corners_px[c] = (pixel_from_tag * in_tag[c].homogeneous()).hnormalized();
  return tag;
}

struct Errors {
  std::vector<double> corners;
  void Add(const std::array<Eigen::Vector2d, 4>& found, const std::array<Eigen::Vector2d, 4>& truth) {
    for (int c = 0; c < 4; ++c) corners.push_back((found[c] - truth[c]).norm());
  }
  double Rms() const {
    double sum = 0.0;
    for (double e : corners) sum += e * e;
    return std::sqrt(sum / std::max<size_t>(1, corners.size()));
  }
  double Max() const { return corners.empty() ? 0.0 : *std::max_element(corners.begin(), corners.end()); }
  int Beyond(double px) const {
    return static_cast<int>(std::count_if(corners.begin(), corners.end(), [px](double e) { return e > px; }));
  }
};

TEST(TemplateFit, FindsSmallTiltedJpegTagCornersToATenthOfAPixel) {
  const auto family = TagFamily::Create("tag36h11");
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> edge(10.0, 32.0);
  DetectorOptions library_options;
  library_options.refine_corners = false;
  library_options.min_decision_margin = 0.0;
  library_options.max_hamming = 2;
  DetectorOptions edge_options = library_options;
  edge_options.refine_corners = true;
  edge_options.template_fit.preferred_below_px = 0.0;  // Edges only.
  const TagDetector library(library_options), edges(edge_options);
  Errors library_errors, edge_errors, fit_errors;
  int found = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const RenderedTag tag = Render(*family, edge(rng), rng);
    const auto detections =
        library.Detect(tag.gray.data, tag.gray.cols, tag.gray.rows, static_cast<int>(tag.gray.step));
    const auto refined =
        edges.Detect(tag.gray.data, tag.gray.cols, tag.gray.rows, static_cast<int>(tag.gray.step));
    if (detections.size() != 1 || refined.size() != 1 || detections[0].id != tag.id) continue;
    ++found;
    std::array<Eigen::Vector2d, 4> corners = detections[0].corners_px;
    const TemplateFitSummary fit = FitTagTemplate(
        tag.gray.data, tag.gray.cols, tag.gray.rows, static_cast<int>(tag.gray.step), family->Bitmap(tag.id),
        family->total_width(), family->width_at_border(), TemplateFitOptions(), &corners);
    ASSERT_EQ(fit.status, TemplateFitStatus::kFitted) << "trial " << trial;
    EXPECT_NEAR(fit.dark_dn, 30.0, 10.0);
    EXPECT_NEAR(fit.light_dn, 215.0, 10.0);
    library_errors.Add(detections[0].corners_px, tag.corners_px);
    edge_errors.Add(refined[0].corners_px, tag.corners_px);
    fit_errors.Add(corners, tag.corners_px);
  }
  std::printf("%d of %d rendered tags decoded (10-32 px, tilt <= %.0f deg, JPEG q%d, blur %.1f px)\n", found,
              kTrials, kMaxTiltDeg, kJpegQuality, kBlurPx);
  for (const auto& [name, errors] : {std::pair<const char*, const Errors&>{"library", library_errors},
                                     {"edge refinement", edge_errors},
                                     {"pattern fit", fit_errors}}) {
    std::printf("  %-16s corner RMS %.3f px, max %.2f px, %d of %zu beyond 0.5 px, %d beyond 1 px\n", name,
                errors.Rms(), errors.Max(), errors.Beyond(0.5), errors.corners.size(), errors.Beyond(1.0));
  }
  EXPECT_GE(found, kTrials / 2);
  EXPECT_LT(fit_errors.Rms(), kMaxFitRmsPx);
  EXPECT_LE(fit_errors.Max(), kMaxFitCornerPx);
  EXPECT_LT(fit_errors.Rms(), 0.5 * library_errors.Rms());
  EXPECT_LT(fit_errors.Rms(), 0.5 * edge_errors.Rms());
}

TEST(TemplateFit, RejectsWhatItCannotFit) {
  const auto family = TagFamily::Create("tag36h11");
  std::mt19937_64 rng(kSeed);
  const RenderedTag tag = Render(*family, 20.0, rng);
  const int stride = static_cast<int>(tag.gray.step);
  const std::vector<uint8_t> bitmap = family->Bitmap(tag.id);
  const TemplateFitOptions options;
  // A bitmap of the wrong size.
  std::array<Eigen::Vector2d, 4> corners = tag.corners_px;
  EXPECT_EQ(FitTagTemplate(tag.gray.data, tag.gray.cols, tag.gray.rows, stride, std::vector<uint8_t>(7), 10,
                           8, options, &corners)
                .status,
            TemplateFitStatus::kRejected);
  // Too small to fit.
  std::array<Eigen::Vector2d, 4> tiny = tag.corners_px;
  const Eigen::Vector2d centre = 0.25 * (tiny[0] + tiny[1] + tiny[2] + tiny[3]);
  for (auto& c : tiny) c = centre + 0.2 * (c - centre);
  EXPECT_EQ(FitTagTemplate(tag.gray.data, tag.gray.cols, tag.gray.rows, stride, bitmap, 10, 8, options, &tiny)
                .status,
            TemplateFitStatus::kOutOfRange);
  // A flat image has no contrast: left as given.
  const cv::Mat flat(tag.gray.size(), CV_8U, cv::Scalar(128));
  corners = tag.corners_px;
  EXPECT_NE(FitTagTemplate(flat.data, flat.cols, flat.rows, static_cast<int>(flat.step), bitmap, 10, 8,
                           options, &corners)
                .status,
            TemplateFitStatus::kFitted);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(corners[c], tag.corners_px[c]);
  // The decoded id's pattern fits far better than any other's: the fit uses
  // the code, not just the border.
  corners = tag.corners_px;
  const TemplateFitSummary right =
      FitTagTemplate(tag.gray.data, tag.gray.cols, tag.gray.rows, stride, bitmap, 10, 8, options, &corners);
  ASSERT_EQ(right.status, TemplateFitStatus::kFitted);
  for (int other_id = 0; other_id < 20; ++other_id) {
    if (other_id == tag.id) continue;
    corners = tag.corners_px;
    const TemplateFitSummary wrong = FitTagTemplate(tag.gray.data, tag.gray.cols, tag.gray.rows, stride,
                                                    family->Bitmap(other_id), 10, 8, options, &corners);
    if (wrong.status != TemplateFitStatus::kFitted && wrong.rms_dn == 0.0)
      continue;  // Refused before solving.
    EXPECT_GT(wrong.rms_dn, kWrongPatternRmsFactor * right.rms_dn)
        << "id " << other_id << " on a tag " << tag.id;
  }
  // Options.
  EXPECT_EQ(options.Check(), "");
  TemplateFitOptions bad;
  bad.max_iterations = 0;
  EXPECT_NE(bad.Check(), "");
  bad = TemplateFitOptions();
  bad.clip_dn = 300.0;
  EXPECT_NE(bad.Check(), "");
}

// The analytic Jacobian (the pattern part) and the Jets (the geometry)
// against central differences, on pixels across a tag's edges and cells.
TEST(TemplateFit, GradientCheckOfThePatternCost) {
  const auto family = TagFamily::Create("tag36h11");
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> where(-4.6, 4.6), value(20.0, 230.0);
  std::vector<Eigen::Vector3d> samples;
  for (int k = 0; k < 60; ++k) samples.emplace_back(where(rng), where(rng), value(rng));
  const double huber_dn = 15.0;  // Small, so that some residuals are on Huber's linear part.
  std::unique_ptr<ceres::CostFunction> cost(
      CreatePatternCostForTest(family->Bitmap(7), family->total_width(), samples, 3.0, 255.0, huber_dn));
  // Near the identity with a tilt, a ramp and a tone curve.
  const double g[8] = {1.02, 0.05, 0.03, -0.04, 0.97, -0.02, 0.004, -0.003};
  const double levels[4] = {30.0, 210.0, 0.01, -0.02};
  const double blur[1] = {0.8}, gamma[1] = {0.9};
  const double* parameters[] = {g, levels, blur, gamma};
  // Central differences of Evaluate, block by block (ceres::GradientChecker's
  // ProbeResults cannot be used from a sanitized binary, see survey_test.cc).
  const int n = static_cast<int>(samples.size());
  const std::vector<int> sizes{8, 4, 1, 1};
  std::vector<std::vector<double>> blocks{{g, g + 8}, {levels, levels + 4}, {blur[0]}, {gamma[0]}};
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_pointers;
  for (int b = 0; b < 4; ++b) jacobians.emplace_back(static_cast<size_t>(n) * sizes[b]);
  for (auto& j : jacobians) jacobian_pointers.push_back(j.data());
  std::vector<double> residuals(n), plus(n), minus(n);
  auto evaluate = [&](std::vector<double>* out, double** jac) {
    std::vector<const double*> p;
    for (const auto& block : blocks) p.push_back(block.data());
    return cost->Evaluate(p.data(), out->data(), jac);
  };
  ASSERT_TRUE(evaluate(&residuals, jacobian_pointers.data()));
  double worst = 0.0;
  for (int b = 0; b < 4; ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double step = kGradientStep * std::max(1.0, std::abs(blocks[b][k]));
      const double saved = blocks[b][k];
      blocks[b][k] = saved + step;
      ASSERT_TRUE(evaluate(&plus, nullptr));
      blocks[b][k] = saved - step;
      ASSERT_TRUE(evaluate(&minus, nullptr));
      blocks[b][k] = saved;
      for (int r = 0; r < n; ++r) {
        const double numeric = (plus[r] - minus[r]) / (2.0 * step);
        const double analytic = jacobians[b][r * sizes[b] + k];
        const double error = std::abs(numeric - analytic) / std::max(1.0, std::abs(numeric));
        worst = std::max(worst, error);
        EXPECT_LT(error, kGradientTolerance) << "block " << b << " entry " << k << " pixel " << r
                                             << ": analytic " << analytic << ", numeric " << numeric;
      }
    }
  }
  std::printf("worst relative Jacobian error %.2e\n", worst);
}

}  // namespace
}  // namespace twintag::tagdb
