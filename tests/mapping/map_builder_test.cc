// End to end on a simulated run: the map builder's trajectory against the
// ground truth, and the map folder it writes.

#include "twintag/mapping/map_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/carmen_import.h"
#include "twintag/mapping/map_export.h"
#include "twintag/mapping/map_io.h"
#include "twintag/mapping/relations.h"
#include "twintag/sim/simulator.h"

namespace twintag::mapping {
namespace {

namespace fs = std::filesystem;
using twintag::testing::SourceDir;
using twintag::testing::TempDir;

// Between scans 1 s apart. Measured 0.054 m, at t = 1.6 s while the first
// submap holds only two scans; elsewhere below 0.03 m (next: seed the first
// submap before matching).
constexpr double kMaxRelativeErrorM = 0.07;
constexpr double kMaxAbsoluteErrorM = 0.10;     // Anywhere on the run, map frame aligned at the start.
constexpr double kMinOccupiedPrecision = 0.95;  // Occupied cells within 0.10 m of a true wall.

TEST(MapBuilder, MapsASimulatedFactoryRun) {
  TempDir dir;
  sim::SimulateOptions simulate;
  simulate.world_file = SourceDir() + "/data/worlds/factory.yaml";
  simulate.variant = "fast";
  simulate.out_dir = dir / "dataset";
  simulate.render_images = false;
  simulate.progress = false;
  sim::RunSimulation(simulate);
  const Dataset dataset = Dataset::Load(dir / "dataset");
  ASSERT_TRUE(dataset.groundtruth.has_value());

  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.trajectory.size(), dataset.scans.size());
  EXPECT_GT(result.summary.local_matches_ok, 0.95 * dataset.scans.size());

  // Ground truth at the scan times, and the map frame (the first scan's pose).
  std::vector<TimedPose2> truth;
  for (const TimedPose3& p : *dataset.groundtruth) truth.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  double worst_absolute = 0.0, worst_relative = 0.0, worst_relative_t = 0.0;
  for (size_t i = 0; i < result.trajectory.size(); ++i) {
    const Pose2 truth_i = *InterpolatePose(truth, result.trajectory[i].t);
    const Pose2 estimate_i = world_from_map * result.trajectory[i].pose;
    worst_absolute = std::max(worst_absolute, (truth_i.translation() - estimate_i.translation()).norm());
    if (i >= 12) {
      const Pose2 truth_delta = InterpolatePose(truth, result.trajectory[i - 12].t)->inverse() * truth_i;
      const Pose2 estimate_delta = result.trajectory[i - 12].pose.inverse() * result.trajectory[i].pose;
      const double e = (truth_delta.translation() - estimate_delta.translation()).norm();
      if (e > worst_relative) {
        worst_relative = e;
        worst_relative_t = result.trajectory[i].t;
      }
    }
  }
  std::printf(
      "worst absolute error %.3f m, worst 1 s relative error %.3f m (at t = %.2f s); %d loops, %d rejected\n",
      worst_absolute, worst_relative, worst_relative_t, result.summary.loops_found,
      result.summary.loops_rejected);
  EXPECT_LT(worst_absolute, kMaxAbsoluteErrorM);
  EXPECT_LT(worst_relative, kMaxRelativeErrorM);

  MapExportOptions export_options;
  const MapExportSummary exported = WriteMapFolder(dir / "map", dataset, result, export_options);
  for (const char* file : {"trajectory.tum", "map.yaml", "map.pgm", "map.bt", "map.png"}) {
    EXPECT_TRUE(fs::exists(dir / ("map/" + std::string(file)))) << file;
  }
  const OccupancyGrid map = ReadMap(dir / "map/map.yaml");
  EXPECT_EQ(map.width(), exported.width);
  const OccupancyGrid truth_map = ReadMap(dir / "dataset/truth/map.yaml");
  long occupied = 0, near_truth = 0;
  for (int row = 0; row < map.height(); ++row) {
    for (int col = 0; col < map.width(); ++col) {
      if (!map.IsOccupied(col, row)) continue;
      ++occupied;
      const Eigen::Vector2d in_world = world_from_map * map.CenterOf(col, row);
      bool found = false;
      for (int dy = -2; dy <= 2 && !found; ++dy) {
        for (int dx = -2; dx <= 2 && !found; ++dx) {
          const Eigen::Vector2i c = truth_map.CellOf(in_world + Eigen::Vector2d(dx, dy) * 0.05);
          found = truth_map.InBounds(c.x(), c.y()) && truth_map.IsOccupied(c.x(), c.y());
        }
      }
      near_truth += found;
    }
  }
  ASSERT_GT(occupied, 500);
  const double precision = static_cast<double>(near_truth) / occupied;
  std::printf("occupied-cell precision %.3f (%ld cells)\n", precision, occupied);
  EXPECT_GE(precision, kMinOccupiedPrecision);
}

// The real MIT CSAIL log against the benchmark relations. Measured 0.0384 m
// mean translational error (bench/mapping); GMapping scores 0.049 m, the
// bound sits between.
constexpr double kCsailMaxMeanErrorM = 0.045;

TEST(MapBuilder, RealCsailLogBeatsGMapping) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real-log mapping skipped";
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  TempDir dir;
  ImportCarmen(shared + "/freiburg/mit-csail.clf", dir / "csail", CarmenImportOptions());
  const Dataset dataset = Dataset::Load(dir / "csail");
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  const RelationsResult r =
      EvaluateRelations(result.trajectory, ReadRelations(shared + "/freiburg/mit-csail.relations"), {});
  std::printf(
      "CSAIL: %.4f +- %.4f m, %.3f +- %.3f deg over %d relations; %d loops (%d rejected), %.1f scans/s\n",
      r.trans_mean_m, r.trans_std_m, r.rot_mean_deg, r.rot_std_deg, r.relations, result.summary.loops_found,
      result.summary.loops_rejected, result.summary.scans_per_second);
  EXPECT_LT(r.trans_mean_m, kCsailMaxMeanErrorM);
}

TEST(MapBuilder, RejectsDatasetsWithoutValidRanges) {
  TempDir dir;
  Dataset dataset;
  dataset.directory = dir.path();
  dataset.info.laser.beams = 3;
  dataset.info.laser.angle_increment_rad = 0.1;
  dataset.info.laser.range_max_m = 30.0;
  EXPECT_THROW(BuildMap(dataset, MapBuilderOptions()), InputError);  // No scans.
  Scan scan;
  scan.ranges_m = {NAN, INFINITY, 0.01f};
  dataset.scans = {scan, scan};
  EXPECT_THROW(BuildMap(dataset, MapBuilderOptions()), InputError);  // No valid range.
}

TEST(MapBuilder, DefaultOptionsAreValid) { EXPECT_EQ(MapBuilderOptions().Check(), ""); }

}  // namespace
}  // namespace twintag::mapping
