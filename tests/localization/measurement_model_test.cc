// The tag measurement model against the dual fixes it describes: rendered
// images of the distance world (a pair 0.6 m apart seen from 1-5 m), our
// detector and corners, the dual fix and its covariance, against the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/trajectory.h"
#include "twintag/localization/tag_fix.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/sim/simulator.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::localization {
namespace {

// Mean normalised estimation error squared of (x, y, yaw) over the fixes at
// each distance: 3 when the covariance is right, above it overconfident (the
// gate and the kidnap test would then trust fixes too much). The default
// 0.3 px is far on the safe side with our refined corners: measured 0.00-0.07
// at 1-5 m (test output). 0.1 px would still pass here, but shifts the
// multi-tag least squares' weights toward the 2 mm floor and loses to its best
// pair (docs/measurements.md, Experiments: the trap paragraph).
constexpr double kMaxMeanNees = 4.5;
constexpr int kMinFixesPerDistance = 10;

TEST(TagMeasurementModel, IsConsistentWithRenderedDualFixes) {
  twintag::testing::TempDir dir;
  sim::SimulateOptions options;
  options.world_file = twintag::testing::SourceDir() + "/data/worlds/distance.yaml";
  options.variant = "fast";
  options.out_dir = dir / "distance";
  options.progress = false;
  sim::RunSimulation(options);
  const Dataset dataset = Dataset::Load(options.out_dir);
  const tagdb::TagDatabase database = tagdb::ReadTagDatabase(options.out_dir + "/truth/tags.yaml");
  std::vector<TimedPose2> truth;
  for (const TimedPose3& p : ReadTum(options.out_dir + "/groundtruth.tum")) {
    truth.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  }
  const tagdb::TagDetector detector(tagdb::DetectorOptions{}, *dataset.camera);
  const TagMeasurementModel model;
  std::map<int, std::pair<double, int>> nees;  // By distance in m: sum, count.
  for (const ImageRecord& image : dataset.images) {
    const cv::Mat gray = cv::imread(dataset.PathOf(image.file), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << image.file;
    const auto detections = detector.Detect(gray.data, gray.cols, gray.rows, static_cast<int>(gray.step));
    const auto observations = MeasureTags(detections, *dataset.camera, dataset.info.camera->base_from_camera,
                                          database, 0.16, model);
    if (observations.size() != 2) continue;
    const TagFix fix = BestTagFix(observations, database, {});
    const auto true_pose = InterpolatePose(truth, image.t);
    if (!fix.ok() || !true_pose) continue;
    const Pose2& t = *true_pose;
    const Eigen::Vector3d e(fix.map_from_base.x - t.x, fix.map_from_base.y - t.y,
                            NormalizeAngle(fix.map_from_base.yaw - t.yaw));
    const int distance =
        static_cast<int>(std::lround(0.5 * (observations[0].distance_m + observations[1].distance_m)));
    auto& [sum, count] = nees[distance];
    sum += e.dot(fix.covariance.inverse() * e);
    ++count;
  }
  for (int distance = 1; distance <= 5; ++distance) {
    ASSERT_TRUE(nees.count(distance)) << distance << " m";
    const auto [sum, count] = nees.at(distance);
    const double mean = sum / count;
    std::printf("%d m: %d dual fixes, mean NEES %.2f (3 = consistent)\n", distance, count, mean);
    EXPECT_GE(count, kMinFixesPerDistance) << distance << " m";
    EXPECT_LT(mean, kMaxMeanNees) << distance << " m";
  }
}

}  // namespace
}  // namespace twintag::localization
