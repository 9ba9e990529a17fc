// The detector wrapper on real photographs, against the corners the
// reference AprilTag detector found (../shared/data/apriltag-images).

#include "twintag/tagdb/detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "testing/temp_dir.h"

namespace twintag::tagdb {
namespace {

namespace fs = std::filesystem;

struct ReferenceTag {
  int id = 0;
  std::array<Eigen::Vector2d, 4> corners;
};

std::vector<ReferenceTag> ReadReference(const std::string& path) {
  std::ifstream in(path);
  std::vector<ReferenceTag> out;
  for (std::string line; std::getline(in, line);) {
    // "id, (x y) x4": keep the numbers, drop the punctuation.
    for (char& c : line) {
      if (c == ',' || c == '(' || c == ')') c = ' ';
    }
    std::istringstream tokens(line);
    std::vector<double> values;
    for (double v; tokens >> v;) values.push_back(v);
    if (values.size() != 9) continue;
    ReferenceTag tag;
    tag.id = static_cast<int>(values[0]);
    // The reference is in the library's own convention (origin at the
    // image's top-left edge); ours puts pixel centres at integers.
    for (int k = 0; k < 4; ++k) tag.corners[k] = {values[1 + 2 * k] - 0.5, values[2 + 2 * k] - 0.5};
    out.push_back(tag);
  }
  return out;
}

TEST(TagDetector, OptionsDefaultsAreValid) { EXPECT_EQ(DetectorOptions().Check(), ""); }

TEST(TagDetector, RejectsBadOptions) {
  DetectorOptions options;
  options.decimate = 0.5;
  EXPECT_THROW(TagDetector{options}, std::invalid_argument);
  options = DetectorOptions();
  options.family = "tag99h99";
  EXPECT_THROW(TagDetector{options}, std::invalid_argument);
}

TEST(TagDetector, AgreesWithReferenceCornersOnRealPhotos) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real-photo check skipped";
  DetectorOptions options;
  options.min_decision_margin = 0.0;  // The reference kept every decode,
  options.max_hamming = 2;            // with the library's default error correction.
  const TagDetector detector(options);
  int matched = 0, reference_total = 0;
  double sum_sq = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& entry : fs::directory_iterator(shared + "/apriltag-images/nasa-photos")) {
    if (entry.path().extension() != ".jpg") continue;
    const cv::Mat gray = cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << entry.path();
    const auto reference = ReadReference(fs::path(entry.path()).replace_extension(".txt").string());
    const auto detections = detector.Detect(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step));
    for (const ReferenceTag& ref : reference) {
      ++reference_total;
      for (const TagDetection& d : detections) {
        if (d.id != ref.id || (d.corners_px[0] - ref.corners[0]).norm() > 3.0) continue;
        ++matched;
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d e = d.corners_px[k] - ref.corners[k];
          sum += e;
          sum_sq += e.squaredNorm();
        }
      }
    }
  }
  const double rms = std::sqrt(sum_sq / std::max(1, 4 * matched));
  std::printf("matched %d of %d reference tags, corner RMS %.3f px, mean offset (%.3f, %.3f) px\n", matched,
              reference_total, rms, sum.x() / std::max(1, 4 * matched), sum.y() / std::max(1, 4 * matched));
  EXPECT_GE(matched, reference_total * 9 / 10);
  EXPECT_LT(rms, 0.75);
  EXPECT_LT(sum.norm() / std::max(1, 4 * matched), 0.1);  // No convention offset left.
}

}  // namespace
}  // namespace twintag::tagdb
