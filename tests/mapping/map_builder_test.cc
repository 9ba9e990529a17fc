// End to end on a simulated run: the map builder's trajectory against the
// ground truth, and the map folder it writes.

#include "twintag/mapping/map_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/common/truth_kidnaps.h"
#include "twintag/evaluation/ate.h"
#include "twintag/evaluation/map_comparison.h"
#include "twintag/evaluation/relation_scan_check.h"
#include "twintag/evaluation/relations.h"
#include "twintag/mapping/carmen_import.h"
#include "twintag/mapping/map_export.h"
#include "twintag/mapping/map_io.h"
#include "twintag/sim/simulator.h"
#include "wrong_closures.h"

namespace twintag::mapping {
namespace {

using evaluation::CheckRelationsAgainstScans;
using evaluation::CompareMaps;
using evaluation::EvaluateRelations;
using evaluation::MapComparison;
using evaluation::MapComparisonOptions;
using evaluation::ReadRelations;
using evaluation::RelationScanCheckResult;
using evaluation::RelationsResult;

namespace fs = std::filesystem;
using twintag::testing::SourceDir;
using twintag::testing::TempDir;

// Between scans 1 s apart. Measured 0.054 m, at t = 1.6 s while the first
// submap holds only two scans; elsewhere below 0.03 m (next: seed the first
// submap before matching).
constexpr double kMaxRelativeErrorM = 0.07;
// Anywhere on the run, map frame aligned at the start. Measured 0.038 m
// (factory fast and omni trap fast); the target was 0.10 m.
constexpr double kMaxAbsoluteErrorM = 0.055;
// Measured 1.000 / 0.9967 (factory), 1.000 / 0.9970 (trap), 1.000 / 1.000
// (dropout room);
// the target is 0.97. Before the free-space policy: 0.60 precision on
// the dropout room.
constexpr double kMinOccupiedPrecision = 0.99;  // Occupied cells within 0.10 m of a true wall.
constexpr double kMinOccupiedRecall = 0.99;     // Seen true walls within 0.10 m of an occupied cell.
constexpr double kOdometryScaleTolerance = 0.004;

// A world file, LiDAR and odometry only, in dir/dataset.
Dataset SimulateWorld(const std::string& world_file, const std::string& variant, const TempDir& dir) {
  sim::SimulateOptions simulate;
  simulate.world_file = world_file;
  simulate.variant = variant;
  simulate.out_dir = dir / "dataset";
  simulate.render_images = false;
  simulate.progress = false;
  sim::RunSimulation(simulate);
  return Dataset::Load(dir / "dataset");
}

// The fast variant of a bundled world.
Dataset SimulateFast(const std::string& world, const TempDir& dir) {
  return SimulateWorld(SourceDir() + "/data/worlds/" + world + ".yaml", "fast", dir);
}

// No free cell where no robot can be: inside an obstacle or beyond the
// outer walls (farther than the comparison's tolerance from true free space).
void ExpectFreeSpaceWithinTheWorld(const MapComparison& c) {
  EXPECT_GT(c.map_free, 0);
  EXPECT_EQ(c.free_inside_obstacles, 0);
  EXPECT_EQ(c.free_beyond_walls, 0);
}

// The map folder written to dir/map against the simulator's true map, the
// map moved into the truth's frame by world_from_map.
MapComparison CompareWithTruth(const TempDir& dir, const Dataset& dataset,
                               const std::vector<TimedPose2>& truth, const Pose2& world_from_map) {
  return CompareMaps(ReadMap(dir / "map/map.yaml"), ReadMap(dir / "dataset/truth/map.yaml"), world_from_map,
                     dataset.info.laser, dataset.scans, truth, MapComparisonOptions());
}

std::vector<TimedPose2> TruthOf(const Dataset& dataset) {
  std::vector<TimedPose2> truth;
  for (const TimedPose3& p : *dataset.groundtruth) truth.push_back({p.t, Pose2::FromIsometry3(p.pose)});
  return truth;
}

// Worst distance between the trajectory (moved by world_from_map) and the truth.
double WorstAbsoluteError(const MapBuildResult& result, const std::vector<TimedPose2>& truth,
                          const Pose2& world_from_map) {
  double worst = 0.0;
  for (const TimedPose2& p : result.trajectory) {
    worst = std::max(
        worst, (InterpolatePose(truth, p.t)->translation() - (world_from_map * p.pose).translation()).norm());
  }
  return worst;
}

TEST(MapBuilder, MapsASimulatedFactoryRun) {
  TempDir dir;
  const Dataset dataset = SimulateFast("factory", dir);
  ASSERT_TRUE(dataset.groundtruth.has_value());

  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.trajectory.size(), dataset.scans.size());
  EXPECT_GT(result.summary.local_matches_ok, 0.95 * dataset.scans.size());

  // Ground truth at the scan times, and the map frame (the first scan's pose).
  const std::vector<TimedPose2> truth = TruthOf(dataset);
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
  // The simulator's odometry reports 1% too far (scale_bias 0.01): learnt
  // from the scans as 0.9927 (truth 0.9901).
  std::printf("odometry scale %.4f over %.0f m\n", result.summary.odometry_scale,
              result.summary.odometry_scale_travel_m);
  EXPECT_NEAR(result.summary.odometry_scale, 1.0 / 1.01, kOdometryScaleTolerance);

  MapExportOptions export_options;
  const MapExportSummary exported = WriteMapFolder(dir / "map", dataset, result, export_options);
  for (const char* file : {"trajectory.tum", "map.yaml", "map.pgm", "map.bt", "map.png"}) {
    EXPECT_TRUE(fs::exists(dir / ("map/" + std::string(file)))) << file;
  }
  const OccupancyGrid map = ReadMap(dir / "map/map.yaml");
  EXPECT_EQ(map.width(), exported.width);
  const OccupancyGrid truth_map = ReadMap(dir / "dataset/truth/map.yaml");
  const MapComparison c = CompareMaps(map, truth_map, world_from_map, dataset.info.laser, dataset.scans,
                                      truth, MapComparisonOptions());
  std::printf("occupied-cell precision %.3f (%ld cells), recall %.3f (%ld observed true cells)\n",
              c.precision, c.map_occupied, c.recall, c.truth_observed);
  ASSERT_GT(c.map_occupied, 500);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_GE(c.recall, kMinOccupiedRecall);
  ExpectFreeSpaceWithinTheWorld(c);
  // The comparison can fail: the same map 0.3 m off in x and y matches little of the truth.
  const MapComparison shifted = CompareMaps(map, truth_map, world_from_map * Pose2(0.3, 0.3, 0.0),
                                            dataset.info.laser, dataset.scans, truth, MapComparisonOptions());
  std::printf("shifted 0.3 m: precision %.3f, recall %.3f\n", shifted.precision, shifted.recall);
  EXPECT_LT(shifted.precision, 0.6);
  EXPECT_LT(shifted.recall, 0.6);
}

// The omni robot of the trap world (fast variant): same targets. Measured
// precision 1.000, recall 0.997, worst absolute error 0.038 m.
TEST(MapBuilder, MapsASimulatedOmniTrapRun) {
  TempDir dir;
  const Dataset dataset = SimulateFast("trap", dir);
  ASSERT_EQ(dataset.info.drive, DriveType::kOmni);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const double worst = WorstAbsoluteError(result, truth, world_from_map);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf("omni trap: worst absolute error %.3f m, precision %.3f, recall %.3f\n", worst, c.precision,
              c.recall);
  EXPECT_LT(worst, kMaxAbsoluteErrorM);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_GE(c.recall, kMinOccupiedRecall);
  ExpectFreeSpaceWithinTheWorld(c);
}

// The room: 1% of the beams lost. Before the free-space policy every
// dropout put an obstacle 5 m out and cleared space through the boxes and
// past the walls (precision 0.60).
TEST(MapBuilder, DropoutsLeaveNoPhantomObstaclesAndNoFreeSpaceBeyondWalls) {
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/dropout_room.yaml", "", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  const MapExportSummary exported = WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const MapComparison c =
      CompareWithTruth(dir, dataset, truth, *InterpolatePose(truth, dataset.scans.front().t));
  std::printf(
      "dropout room: %ld no-return rays, %ld stopped at a wall; precision %.3f, recall %.3f, %ld free\n",
      exported.occupancy.no_return_rays, exported.occupancy.no_return_rays_stopped, c.precision, c.recall,
      c.map_free);
  EXPECT_GT(exported.occupancy.no_return_rays, 500);  // The room really lost beams.
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_GE(c.recall, kMinOccupiedRecall);
  ExpectFreeSpaceWithinTheWorld(c);
}

// Confident wrong closures (1 m off, up to 0.3 rad) between random nodes: the
// back end must drop them and keep the map. Measured on this run: 50 of 50
// rejected, map identical to the run without them (bench/wrong-closures).
TEST(MapBuilder, WrongClosuresAreRejectedAndLeaveTheMap) {
  TempDir dir;
  const Dataset dataset = SimulateFast("factory", dir);
  const MapBuilderOptions options;
  bench::WrongClosureOptions wrong;
  wrong.count = 50;
  bench::WrongClosures injector(wrong, options);
  const MapBuildResult result = BuildMapInjecting(dataset, options, {}, &injector);
  EXPECT_EQ(result.summary.injected, 50);
  EXPECT_EQ(result.summary.injected_rejected, 50);
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  EXPECT_LT(WorstAbsoluteError(result, truth, *InterpolatePose(truth, dataset.scans.front().t)),
            kMaxAbsoluteErrorM);
}

// The real MIT CSAIL log against the benchmark relations. Measured 0.0287 m
// mean translational error (0.0341 before the front end let the scan, not
// the lagging odometry, set the angle in fast turns); GMapping scores
// 0.049 m.
constexpr double kCsailMaxMeanErrorM = 0.033;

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

  // What holds the figure up is the reference, not the alignment: on the
  // relations between scans <= 1 s apart our poses lay the two scans on each
  // other better than the reference does (measured 948 of 1040; residual
  // 0.0071 m against 0.0112), and the two scans fitted to each other sit
  // 0.0248 m from the reference (our poses 0.0264). 533 of those reference
  // translations are the wheel odometry's, to 1.5 mm.
  const RelationScanCheckResult c = CheckRelationsAgainstScans(
      dataset, result.trajectory, ReadRelations(shared + "/freiburg/mit-csail.relations"), {});
  std::printf(
      "CSAIL scan check: %d of %d fit better; residual %.4f vs reference %.4f m; fitted error %.4f m\n",
      c.trajectory_fits_better, c.checked, c.trajectory_residual_mean_m, c.reference_residual_mean_m,
      c.fitted_error_mean_m);
  EXPECT_GT(c.trajectory_fits_better, 0.85 * c.checked);
  EXPECT_LT(c.trajectory_residual_mean_m, 0.008);
  EXPECT_GT(c.reference_residual_mean_m, 0.010);
  EXPECT_GT(c.fitted_error_mean_m, 0.022);
  EXPECT_GT(c.reference_is_odometry, 500);
}

// The simulator's kidnap start (truth/kidnaps.csv: one kidnap).
double KidnapStart(const TempDir& dir) {
  std::ifstream in(dir / "dataset/truth/kidnaps.csv");
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  return std::stod(line);
}

// The first scan at or after t.
int ScanAt(const Dataset& dataset, double t) {
  int i = 0;
  while (i + 1 < static_cast<int>(dataset.scans.size()) && dataset.scans[i].t < t - 1e-6) ++i;
  return i;
}

// Carried back onto mapped ground: one break, at the kidnap's first scan; the
// second piece joined by matching; the map and every pose as good as a
// recording without a break. Measured: break at the kidnap's scan, joined 55
// scans later (score 0.96), precision / recall 1.000 / 1.000, worst absolute
// error 0.043 m (in the unjoined stretch, carried by odometry), ATE 4.8 mm.
TEST(MapBuilder, KidnapInsideARecordingStartsAPieceAndJoinsIt) {
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/kidnap_room.yaml", "", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.summary.breaks, 1);
  ASSERT_EQ(result.pieces.size(), 2u);
  EXPECT_EQ(result.pieces[1].first_scan, ScanAt(dataset, KidnapStart(dir)));
  EXPECT_EQ(result.pieces[0].status, TrajectoryPiece::Status::kMap);
  ASSERT_EQ(result.pieces[1].status, TrajectoryPiece::Status::kJoined) << result.pieces[1].why;
  EXPECT_GT(result.pieces[1].join_score, 0.9);
  ASSERT_EQ(result.trajectory.size(), dataset.scans.size());  // Every scan is in the map.
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  EXPECT_TRUE(fs::exists(dir / "map/pieces.csv"));
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const double worst = WorstAbsoluteError(result, truth, world_from_map);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf(
      "kidnap room: joined at scan %d (score %.2f), worst absolute error %.3f m, precision %.3f, "
      "recall %.3f\n",
      result.pieces[1].joined_at_scan, result.pieces[1].join_score, worst, c.precision, c.recall);
  EXPECT_LT(worst, kMaxAbsoluteErrorM);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_GE(c.recall, kMinOccupiedRecall);
  ExpectFreeSpaceWithinTheWorld(c);
}

// Carried into a room it never saw: the pieces cannot be joined. The map is
// the first (larger) piece alone, the second is kept apart with its own
// trajectory file, and the reason is given. Measured precision 1.000.
TEST(MapBuilder, PiecesThatNeverOverlapAreKeptApartAndSaidSo) {
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/two_rooms.yaml", "", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.pieces.size(), 2u);
  EXPECT_EQ(result.pieces[1].first_scan, ScanAt(dataset, KidnapStart(dir)));
  ASSERT_EQ(result.pieces[1].status, TrajectoryPiece::Status::kApart);
  EXPECT_FALSE(result.pieces[1].why.empty());
  EXPECT_EQ(result.summary.pieces_apart, 1);
  EXPECT_EQ(static_cast<int>(result.trajectory.size()), result.pieces[1].first_scan);
  EXPECT_EQ(static_cast<int>(result.pieces[1].trajectory.size()),
            result.pieces[1].last_scan - result.pieces[1].first_scan + 1);
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  EXPECT_TRUE(fs::exists(dir / "map/piece_2.tum"));
  EXPECT_EQ(ReadTum(dir / "map/trajectory.tum").size(), result.trajectory.size());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf("two rooms: piece 2 apart (%s); precision %.3f\n", result.pieces[1].why.c_str(), c.precision);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_LT(WorstAbsoluteError(result, truth, world_from_map), kMaxAbsoluteErrorM);
  ExpectFreeSpaceWithinTheWorld(c);
}

// A gap in the recording (a logger restarted, a bag split): scans and
// odometry samples between t0 and t1 dropped.
void DropRecordingBetween(Dataset* dataset, double t0, double t1) {
  auto outside = [&](double t) { return t < t0 || t > t1; };
  std::vector<Scan> scans;
  for (Scan& scan : dataset->scans)
    if (outside(scan.t)) scans.push_back(std::move(scan));
  dataset->scans = std::move(scans);
  std::vector<OdomSample> odometry;
  for (const OdomSample& o : dataset->odometry)
    if (outside(o.t)) odometry.push_back(o);
  dataset->odometry = std::move(odometry);
}

// The door rooms (tests/mapping/data/door_rooms.yaml) with 3 s cut out of
// the recording, starting `delay_s` after the robot is 1 m before the door
// (x = 6) on its way through; returns the cut's start.
constexpr double kDoorGapS = 3.0;
double DoorRoomsWithAGap(const TempDir& dir, double delay_s, Dataset* dataset) {
  *dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/door_rooms.yaml", "", dir);
  double gap_start = 0.0;
  for (const TimedPose3& p : *dataset->groundtruth) {
    if (p.pose.translation().x() > 5.0) {
      gap_start = p.t + delay_s;
      break;
    }
  }
  DropRecordingBetween(dataset, gap_start, gap_start + kDoorGapS);
  return gap_start;
}

// The recording stops for 3 s while the robot drives through the door, the
// odometry running on. After the gap the scans see the second room, which
// the submaps saw only through the door: they fit far worse than before, as
// after a kidnap, but the odometry carried the robot there. The submaps
// restart at the odometry's pose and the map is one piece. Measured: the
// restart 2.1 s after the gap, precision / recall 1.000 / 1.000, worst
// absolute error 0.040 m (ATE 6.6 mm by `twintag eval map`). Without the rule
// (gap_seconds beyond the gap) the same misfits are a break: the second room
// kept apart as ambiguous (its walls fit the first room turned half round),
// and with the gap 0.56 s later joined there before the ray check (precision
// 0.17).
TEST(MapBuilder, AGapTheOdometryCrossedIsNotABreak) {
  TempDir dir;
  Dataset dataset;
  const double gap_start = DoorRoomsWithAGap(dir, 0.0, &dataset);
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  EXPECT_EQ(result.summary.breaks, 0);
  ASSERT_EQ(result.summary.gap_restarts_t.size(), 1u);
  EXPECT_GT(result.summary.gap_restarts_t[0], gap_start + kDoorGapS);
  EXPECT_LT(result.summary.gap_restarts_t[0], gap_start + kDoorGapS + 3.0);
  ASSERT_EQ(result.trajectory.size(), dataset.scans.size());
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const double worst = WorstAbsoluteError(result, truth, world_from_map);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf(
      "door rooms, gap at %.1f s: restart at %.2f s, worst absolute error %.3f m, precision %.3f, recall "
      "%.3f\n",
      gap_start, result.summary.gap_restarts_t[0], worst, c.precision, c.recall);
  EXPECT_LT(worst, kMaxAbsoluteErrorM);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
  EXPECT_GE(c.recall, kMinOccupiedRecall);
  ExpectFreeSpaceWithinTheWorld(c);

  // The scenario is a misfit at all: without the rule it breaks.
  MapBuilderOptions no_rule;
  no_rule.breaks.gap_seconds = 1e9;
  EXPECT_EQ(BuildMap(dataset, no_rule).summary.breaks, 1);
}

// The same door rooms with the gap 0.56 s later and the gap rule off: a break
// whose second piece (the second room, which the first piece saw only
// through the door) fits the first room turned half round by its walls, at
// 0.88, better than anywhere else. What stands in the rooms differs: at that
// place 40% of the scan's rays pass through the first room's press, more
// return from its free floor (max_contradicted 0.3). Measured: 9 such places
// refused, the piece kept apart, precision 1.000; without the check
// (`join: {max_contradicted: 1.0}`) joined there, precision 0.17, ATE 3.6 m.
TEST(MapBuilder, AJoinTheScansRaysContradictIsRefused) {
  TempDir dir;
  Dataset dataset;
  DoorRoomsWithAGap(dir, 0.56, &dataset);
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  MapBuilderOptions no_gap_rule;
  no_gap_rule.breaks.gap_seconds = 1e9;
  const MapBuildResult result = BuildMap(dataset, no_gap_rule);
  ASSERT_EQ(result.pieces.size(), 2u);
  ASSERT_EQ(result.pieces[1].status, TrajectoryPiece::Status::kApart);
  EXPECT_NE(result.pieces[1].why.find("contradicted"), std::string::npos) << result.pieces[1].why;
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf("door rooms without the gap rule: piece 2 apart (%s); precision %.3f\n",
              result.pieces[1].why.c_str(), c.precision);
  EXPECT_GE(c.precision, kMinOccupiedPrecision);
}

// Poses outside the carries: a carried scan's pose is the odometry's, which
// did not move, and nothing can know where it was.
std::vector<TimedPose2> OutsideCarries(const std::vector<TimedPose2>& poses, const TempDir& dir) {
  constexpr double kMarginS = 0.1;
  const std::vector<KidnapInterval> carries = ReadKidnaps(dir / "dataset/truth/kidnaps.csv");
  std::vector<TimedPose2> out;
  for (const TimedPose2& p : poses) {
    bool carried = false;
    for (const KidnapInterval& k : carries)
      carried |= p.t >= k.t_start - kMarginS && p.t <= k.t_end + kMarginS;
    if (!carried) out.push_back(p);
  }
  return out;
}

// The faults world's room and stops (tests/mapping/data/two_stops.yaml): the
// east stop's scans fit a west view of the room turned half round at
// 0.64-0.81, rays through its walls and off its free floor 14-31% of them;
// right places 1%. Joins are held to 4 times the recording's own median
// (0.6%: 0.05). Measured: the map is the east stop's two pieces, the west
// stop's two joined to each other and kept apart (their places in the map
// refused as contradicted); worst error after a rigid fit, carries left out:
// the map 0.025 m, the part kept apart 0.044 m. With a flat 30% bar (as
// before) the east stop's first piece is joined half round into the west's:
// 4.2 m.
TEST(MapBuilder, ALookAlikeTurnedHalfRoundIsNotJoined) {
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/two_stops.yaml", "", dir);
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const auto worst_error = [&](const std::vector<TimedPose2>& poses) {
    return evaluation::ComputeAte(truth, OutsideCarries(poses, dir), evaluation::AteAlignment::kSe2).max_m;
  };
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.pieces.size(), 4u);
  std::vector<TimedPose2> apart;  // The pieces kept apart share one frame when joined to each other.
  for (const TrajectoryPiece& piece : result.pieces) {
    std::printf("two stops: piece %d-%d: %s\n", piece.first_scan, piece.last_scan, piece.why.c_str());
    if (piece.status == TrajectoryPiece::Status::kApart)
      apart.insert(apart.end(), piece.trajectory.begin(), piece.trajectory.end());
  }
  EXPECT_EQ(result.pieces[2].status, TrajectoryPiece::Status::kApart);
  EXPECT_GE(result.pieces[2].joined_at_scan, 0) << "the west stop's pieces join each other";
  const double map_worst = worst_error(result.trajectory), apart_worst = worst_error(apart);
  std::printf("two stops: worst error, map %.3f m, kept apart %.3f m\n", map_worst, apart_worst);
  EXPECT_LT(map_worst, kMaxAbsoluteErrorM);
  EXPECT_LT(apart_worst, kMaxAbsoluteErrorM);

  MapBuilderOptions flat_bar;  // The check before: 30% whatever the laser.
  flat_bar.join.contradicted_floor = flat_bar.join.max_contradicted;
  const double flat_worst = worst_error(BuildMap(dataset, flat_bar).trajectory);
  std::printf("two stops with a flat 30%% bar: worst error %.3f m\n", flat_worst);
  EXPECT_GT(flat_worst, 1.0);
}

// The recording cut 1.5 s after the second carry: too short to confirm the
// break, the run of misfits it ends in is kept apart (as the faults world's
// last carry: its map went from precision 0.14 to 1.000 with it), the map's
// poses stay right. Measured: 32 scans (2.5 s) kept apart; worst error 0.015 m.
TEST(MapBuilder, ARecordingThatEndsInAKidnapKeepsItsLastScansApart) {
  TempDir dir;
  Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/two_stops.yaml", "", dir);
  const std::vector<KidnapInterval> carries = ReadKidnaps(dir / "dataset/truth/kidnaps.csv");
  ASSERT_GE(carries.size(), 2u);
  DropRecordingBetween(&dataset, carries[1].t_end + 1.5, 1e9);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_GE(result.pieces.size(), 3u);
  const TrajectoryPiece& last = result.pieces.back();
  std::printf("ends in a kidnap: last piece %d-%d: %s\n", last.first_scan, last.last_scan, last.why.c_str());
  ASSERT_EQ(last.status, TrajectoryPiece::Status::kApart);
  EXPECT_NE(last.why.find("recording ended"), std::string::npos) << last.why;
  EXPECT_NEAR(dataset.scans[last.first_scan].t, carries[1].t_start, 0.3);
  const double worst = evaluation::ComputeAte(TruthOf(dataset), OutsideCarries(result.trajectory, dir),
                                              evaluation::AteAlignment::kSe2)
                           .max_m;
  std::printf("ends in a kidnap: map's worst error %.3f m\n", worst);
  EXPECT_LT(worst, kMaxAbsoluteErrorM);
}

// A gap the odometry says nothing of (carried while the recording paused,
// wheels still) is still a break: the two rooms' kidnap with the scans cut
// around the carry. The pieces never overlap: the second is kept apart.
TEST(MapBuilder, AGapTheOdometrySaysNothingOfStillBreaks) {
  TempDir dir;
  Dataset dataset = SimulateWorld(SourceDir() + "/tests/mapping/data/two_rooms.yaml", "", dir);
  const double kidnap = KidnapStart(dir);
  DropRecordingBetween(&dataset, kidnap - 0.5, kidnap + 2.5);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  EXPECT_TRUE(result.summary.gap_restarts_t.empty());
  ASSERT_EQ(result.summary.breaks, 1);
  ASSERT_EQ(result.pieces.size(), 2u);
  EXPECT_EQ(result.pieces[1].first_scan, ScanAt(dataset, kidnap + 2.5));
  EXPECT_EQ(result.pieces[1].status, TrajectoryPiece::Status::kApart);
}

// The long corridor (fast variant): the scans say little along it, so the
// front end holds that direction at the odometry (hold_degenerate_ratio).
// Measured: precision 0.987, recall 0.973 (without the hold 0.941 / 0.895,
// trajectory ATE 1.21 m; with it 0.13 m).
TEST(MapBuilder, CorridorKeepsItsLength) {
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  constexpr double kMinCorridorPrecision = 0.98, kMinCorridorRecall = 0.965;
  constexpr double kMaxCorridorAteM = 0.18;
  // Measured 26 inside obstacles and 14 beyond the walls, ATE 0.106 m: the
  // issue wants none (not met: one pass, the map as long as the odometry
  // says; the bound catches it getting worse).
  constexpr long kMaxStrayFreeCells = 60;
  TempDir dir;
  const Dataset dataset = SimulateFast("corridor", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  // As `twintag eval map`: the map moved into the truth's frame by the
  // trajectory's rigid fit (the drift along the corridor spread over it).
  const evaluation::AteResult fit =
      evaluation::ComputeAte(truth, result.trajectory, evaluation::AteAlignment::kSe2);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, fit.truth_from_estimate);
  std::printf("corridor: trajectory ATE %.3f m, precision %.3f, recall %.3f, free inside %ld, beyond %ld\n",
              fit.rmse_m, c.precision, c.recall, c.free_inside_obstacles, c.free_beyond_walls);
  EXPECT_LT(fit.rmse_m, kMaxCorridorAteM);
  EXPECT_GE(c.precision, kMinCorridorPrecision);
  EXPECT_GE(c.recall, kMinCorridorRecall);
  EXPECT_LE(c.free_inside_obstacles + c.free_beyond_walls, kMaxStrayFreeCells);
}

// The full trap world: carried to a place of its 180-degree symmetric hall.
// A LiDAR-only join has two equally good answers, so the second piece is kept
// apart; the map is the first piece, which drove the whole ring. The issue's
// target: precision and recall >= 0.95 (before: 0.200 / 0.174). Measured
// 1.000 / 0.985.
TEST(MapBuilder, FullTrapWithItsKidnapMapsTheRing) {
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  constexpr double kMinTrapPrecision = 0.99, kMinTrapRecall = 0.975;
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/data/worlds/trap.yaml", "", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  ASSERT_EQ(result.pieces.size(), 2u);
  EXPECT_EQ(result.pieces[1].first_scan, ScanAt(dataset, KidnapStart(dir)));
  EXPECT_EQ(result.pieces[1].status, TrajectoryPiece::Status::kApart);
  EXPECT_NE(result.pieces[1].why.find("ambiguous"), std::string::npos) << result.pieces[1].why;
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const Pose2 world_from_map = *InterpolatePose(truth, dataset.scans.front().t);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, world_from_map);
  std::printf("full trap: piece 2 %s; precision %.3f, recall %.3f\n", result.pieces[1].why.c_str(),
              c.precision, c.recall);
  EXPECT_GE(c.precision, kMinTrapPrecision);
  EXPECT_GE(c.recall, kMinTrapRecall);
  ExpectFreeSpaceWithinTheWorld(c);
}

// The full rack hall: five identical pallet rows at a 1.5 m pitch, aisles
// 3.6 m apart that look alike. A loop search over the usual +-7 m put aisle 4
// onto aisle 3 and scans one pitch along their aisle (before: precision
// 0.256, recall 0.228); the window sized by the graph's travel keeps them
// apart. Measured 1.000 / 0.988-0.995, trajectory ATE 8 mm.
TEST(MapBuilder, RackHallKeepsItsLookAlikeAislesApart) {
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  constexpr double kMinRackPrecision = 0.99, kMinRackRecall = 0.98;
  constexpr double kMaxRackAteM = 0.02;
  TempDir dir;
  const Dataset dataset = SimulateWorld(SourceDir() + "/data/worlds/rackhall.yaml", "", dir);
  const MapBuildResult result = BuildMap(dataset, MapBuilderOptions());
  EXPECT_EQ(result.summary.breaks, 0);
  WriteMapFolder(dir / "map", dataset, result, MapExportOptions());
  const std::vector<TimedPose2> truth = TruthOf(dataset);
  const evaluation::AteResult fit =
      evaluation::ComputeAte(truth, result.trajectory, evaluation::AteAlignment::kSe2);
  const MapComparison c = CompareWithTruth(dir, dataset, truth, fit.truth_from_estimate);
  std::printf(
      "rack hall: trajectory ATE %.4f m, precision %.3f, recall %.3f; %d closures (%d rejected, %d fit two "
      "places)\n",
      fit.rmse_m, c.precision, c.recall, result.summary.loops_found, result.summary.loops_rejected,
      result.summary.loops_ambiguous);
  EXPECT_LT(fit.rmse_m, kMaxRackAteM);
  EXPECT_GE(c.precision, kMinRackPrecision);
  EXPECT_GE(c.recall, kMinRackRecall);
  ExpectFreeSpaceWithinTheWorld(c);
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
