// The detection thread's hand-over: images in, observations out with their
// own stamps, the newest image wins, bad frames are counted.
#include "twintag/live/tag_worker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "twintag/tagdb/tag_family.h"

namespace twintag::live {
namespace {

constexpr double kDepthM = 1.5;
constexpr double kTagSizeM = 0.16;
constexpr double kPositionToleranceM = 0.01;  // IPPE on a clean 64 px tag at 1.5 m.
constexpr double kWaitS = 30.0;               // Bound on every wait (sanitizer builds are slow).

CameraModel TestCamera() {
  CameraModel camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 600.0;
  camera.cx = 319.5;
  camera.cy = 239.5;
  return camera;
}

// Two tags facing the camera at kDepthM, centred at pixels (220, 240) and
// (420, 240): a fronto-parallel tag is an axis-aligned square of cells.
CameraFrame TwoTagFrame(double t) {
  const CameraModel camera = TestCamera();
  CameraFrame frame;
  frame.t = t;
  frame.width = camera.width;
  frame.height = camera.height;
  frame.camera = camera;
  frame.gray.assign(static_cast<size_t>(camera.width) * camera.height, 200);
  const auto family = tagdb::TagFamily::Create("tag36h11");
  const double cell_px = camera.fx * kTagSizeM / kDepthM / family->width_at_border();
  const int n = family->total_width();
  for (const auto& [id, centre_u] : {std::pair<int, double>{1, 220.0}, {2, 420.0}}) {
    const std::vector<uint8_t> bits = family->Bitmap(id);
    const double left = centre_u - 0.5 * n * cell_px, top = 239.5 - 0.5 * n * cell_px;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        // Pixel centres at integers: pixel u covers [u - 0.5, u + 0.5).
        const int col = static_cast<int>(std::floor((u - left + 0.5) / cell_px));
        const int row = static_cast<int>(std::floor((v - top + 0.5) / cell_px));
        if (col < 0 || row < 0 || col >= n || row >= n) continue;
        frame.gray[static_cast<size_t>(v) * camera.width + u] = bits[row * n + col] ? 230 : 20;
      }
    }
  }
  return frame;
}

tagdb::TagDatabase TwoTags() {
  tagdb::TagDatabase db;
  for (int id : {1, 2}) {
    tagdb::TagRecord tag;
    tag.id = id;
    tag.size_m = kTagSizeM;
    db.tags.push_back(tag);
  }
  return db;
}

TEST(TagWorker, DetectsOffTheCallersThreadAndKeepsTheImagesStamp) {
  const tagdb::TagDatabase db = TwoTags();
  TagWorker worker(tagdb::DetectorOptions(), &db, kTagSizeM, localization::TagMeasurementModel());
  worker.Submit(TwoTagFrame(12.25));
  ASSERT_TRUE(worker.WaitIdle(kWaitS));
  const std::vector<TagBatch> batches = worker.Take();
  ASSERT_EQ(batches.size(), 1u);
  EXPECT_EQ(batches[0].t, 12.25);
  ASSERT_EQ(batches[0].observations.size(), 2u);
  for (const localization::TagObservation& o : batches[0].observations) {
    const double u = o.id == 1 ? 220.0 : 420.0;
    const Eigen::Vector3d expected((u - 319.5) * kDepthM / 600.0, 0.0, kDepthM);
    EXPECT_LT((o.base_from_tag.translation() - expected).norm(), kPositionToleranceM)
        << "tag " << o.id << " at " << o.base_from_tag.translation().transpose();
  }
  EXPECT_TRUE(worker.Take().empty());
}

TEST(TagWorker, TheNewestImageReplacesOneStillWaiting) {
  const tagdb::TagDatabase db = TwoTags();
  TagWorker worker(tagdb::DetectorOptions(), &db, kTagSizeM, localization::TagMeasurementModel());
  const CameraFrame frame = TwoTagFrame(0.0);
  for (int k = 0; k < 8; ++k) {
    CameraFrame f = frame;
    f.t = k;
    worker.Submit(std::move(f));
  }
  ASSERT_TRUE(worker.WaitIdle(kWaitS));
  const TagWorkerCounters c = worker.counters();
  EXPECT_EQ(c.submitted, 8);
  EXPECT_EQ(c.processed + c.dropped, 8);
  EXPECT_GE(c.dropped, 1);  // Eight submits take microseconds, a detection milliseconds.
  const std::vector<TagBatch> batches = worker.Take();
  ASSERT_FALSE(batches.empty());
  EXPECT_EQ(batches.back().t, 7.0);  // The last one is never dropped.
  for (size_t i = 1; i < batches.size(); ++i) EXPECT_LT(batches[i - 1].t, batches[i].t);
}

TEST(TagWorker, AFrameThatDoesNotMatchItsCameraIsRefused) {
  const tagdb::TagDatabase db = TwoTags();
  TagWorker worker(tagdb::DetectorOptions(), &db, kTagSizeM, localization::TagMeasurementModel());
  CameraFrame frame = TwoTagFrame(1.0);
  frame.camera.width = 1280;  // camera_info of another resolution.
  worker.Submit(std::move(frame));
  ASSERT_TRUE(worker.WaitIdle(kWaitS));
  EXPECT_EQ(worker.counters().refused, 1);
  EXPECT_TRUE(worker.Take().empty());
}

}  // namespace
}  // namespace twintag::live
