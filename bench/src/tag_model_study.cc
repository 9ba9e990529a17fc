// bench/tag-model: calibrates the tag measurement model on rendered views of
// a tag pair at 1-9 m and 0-55 deg (tag_pair_views.h), and shows the dual
// fixes' consistency under the defaults and under the fit.
//   tag_model_study [views_per_cell] [seed]
// Per corner method, the tag centre's error across the ray (horizontally)
// and the apparent size's error (the depth's) are fitted in pixels as
// PixelNoise (tag_measurement.h) by maximum likelihood, scaled to their
// second moment; then every view's dual fix is scored: mean NEES over
// (x, y, yaw), 3 when consistent.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "tag_pair_views.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/tagdb/tag_pose.h"

namespace twintag::bench {
namespace {

using localization::PixelNoise;
using localization::TagMeasurementModel;

struct Residual {
  double side_px;
  double smear_px;
  double error_px;
};

struct MethodSamples {
  // Across the ray, horizontally: what a ground robot's fix uses (motion
  // blur is horizontal too; the vertical error is smaller).
  std::vector<Residual> centre;
  std::vector<Residual> size;
};

double NegativeLogLikelihood(const std::vector<Residual>& samples, const PixelNoise& noise) {
  double sum = 0.0;
  for (const Residual& r : samples) {
    const double sigma = noise.At(r.side_px, r.smear_px);
    sum += 2.0 * std::log(sigma) + r.error_px * r.error_px / (sigma * sigma);
  }
  return sum;
}

PixelNoise Fit(const std::vector<Residual>& samples) {
  std::vector<double> grid = {0.0};
  for (double v = 0.0005; v < 0.5; v *= 1.12) grid.push_back(v);
  PixelNoise best{0.1, 0.0, 0.0};
  double best_nll = NegativeLogLikelihood(samples, best);
  for (double base : grid) {
    for (double at_32 : grid) {
      if (base + at_32 <= 0.0) continue;
      for (double smear_gain : grid) {
        const PixelNoise candidate{base, at_32, smear_gain};
        const double nll = NegativeLogLikelihood(samples, candidate);
        if (nll < best_nll) best_nll = nll, best = candidate;
      }
    }
  }
  // The shape from the likelihood, the scale from the second moment (the
  // fixes' NEES is one, and the errors have tails).
  double sum_z2 = 0.0;
  for (const Residual& r : samples) sum_z2 += std::pow(r.error_px / best.At(r.side_px, r.smear_px), 2);
  const double scale = std::sqrt(sum_z2 / samples.size());
  return {scale * best.base_px, scale * best.at_32px, scale * best.smear_gain};
}

std::map<tagdb::CornerMethod, MethodSamples> CollectResiduals(const TagPairViews& views,
                                                              const TagMeasurementModel& model) {
  std::map<tagdb::CornerMethod, MethodSamples> out;
  const double focal = 0.5 * (views.camera.fx + views.camera.fy);
  for (const TagPairView& v : views.views) {
    const double smear = model.SmearPx(focal, v.yaw_rate_radps);
    const Eigen::Isometry3d camera_from_map =
        (v.map_from_base.ToIsometry3() * views.base_from_camera).inverse();
    for (const tagdb::TagDetection& d : v.detections) {
      const tagdb::TagRecord& record = *views.database.Find(d.id);
      const auto candidates = tagdb::EstimateCameraFromTag(d.corners_px, views.camera, record.size_m);
      if (candidates.empty()) continue;
      const Eigen::Vector3d truth = camera_from_map * record.map_from_tag.translation();
      const Eigen::Vector3d e = candidates.front().camera_from_tag.translation() - truth;
      const double distance = truth.norm();
      const Eigen::Vector3d along = truth / distance;
      const Eigen::Vector3d across = along.cross(Eigen::Vector3d::UnitY()).normalized();
      const double side = localization::TagSidePx(d.corners_px);
      MethodSamples& samples = out[d.corner_method];
      samples.centre.push_back({side, smear, e.dot(across) * focal / distance});
      samples.size.push_back({side, smear, e.dot(along) * side / distance});
    }
  }
  return out;
}

void PrintNoise(const char* name, const localization::CornerMethodNoise& noise) {
  std::printf("  %-13s = {{%.4f, %.4f, %.4f}, {%.4f, %.4f, %.4f}};  // centre, size\n", name,
              noise.centre.base_px, noise.centre.at_32px, noise.centre.smear_gain, noise.size.base_px,
              noise.size.at_32px, noise.size.smear_gain);
}

int Main(int argc, char** argv) {
  TagPairViewOptions options;
  if (argc > 1) options.views_per_cell = std::stoi(argv[1]);
  if (argc > 2) options.seed = std::stoull(argv[2]);
  const TagPairViews views = RenderTagPairViews(options);

  TagMeasurementModel fitted;
  std::printf(
      "## Fit (%zu views, seed %llu)\n\n| corner method | tags | centre px | size px |\n|---|---|---|---|\n",
      views.views.size(), static_cast<unsigned long long>(options.seed));
  for (const auto& [method, samples] : CollectResiduals(views, fitted)) {
    localization::CornerMethodNoise& noise = method == tagdb::CornerMethod::kEdges      ? fitted.edges
                                             : method == tagdb::CornerMethod::kTemplate ? fitted.template_fit
                                                                                        : fitted.library;
    // Too few tags to fit: keep the default.
    if (samples.size.size() >= 20) noise = {Fit(samples.centre), Fit(samples.size)};
    std::printf(
        "| %s | %zu | hypot(%.4f, %.4f * 32 / side, %.4f * smear^2 / side) | hypot(%.4f, %.4f * 32 / side, "
        "%.4f * smear^2 / side) |\n",
        tagdb::CornerMethodName(method), samples.size.size(), noise.centre.base_px, noise.centre.at_32px,
        noise.centre.smear_gain, noise.size.base_px, noise.size.at_32px, noise.size.smear_gain);
  }
  std::printf("\nAs TagMeasurementModel's defaults:\n");
  PrintNoise("edges", fitted.edges);
  PrintNoise("template_fit", fitted.template_fit);
  PrintNoise("library", fitted.library);

  const TagMeasurementModel defaults;
  const auto before = ScoreDualFixes(views, defaults, options.tag_size_m);
  const auto after = ScoreDualFixes(views, fitted, options.tag_size_m);
  std::printf(
      "\n## Dual fixes\n\n| distance m | fixes | position RMS mm | mean NEES, defaults | mean NEES, fit |\n"
      "|---|---|---|---|---|\n");
  for (const auto& [distance, c] : before) {
    std::printf("| %.0f | %d | %.1f | %.2f | %.2f |\n", distance, c.fixes, 1e3 * c.PositionRms(),
                c.MeanNees(), after.at(distance).MeanNees());
  }
  return 0;
}

}  // namespace
}  // namespace twintag::bench

int main(int argc, char** argv) { return twintag::bench::Main(argc, argv); }
