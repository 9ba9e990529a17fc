// The map builder's loop search (mapping/src/loop_closure_search.h) on its
// own: a robot drives twice round a loop in the tiny room
// (tests/testing/fixtures.h) with odometry 3% long, the front end and the back
// end fed as BuildMap feeds them. The closures the search offers must agree
// with the true relative pose but the odd look-alike, which the back end's
// optimisation must then drop.
#include "loop_closure_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "local_slam.h"
#include "piece_join_search.h"
#include "pose_graph_backend.h"
#include "testing/fixtures.h"

namespace twintag::mapping {
namespace {

constexpr uint64_t kSeed = 23;
constexpr double kOdometryScale = 1.03;
// Closures within this of the truth: all but the odd look-alike (printed).
constexpr double kClosureToleranceM = 0.05;
constexpr double kClosureToleranceRad = 0.017;  // Measured worst 0.0112 rad.
// The closure's error (in its `to` node's frame) in its own sigmas.
double WhitenedError(const PoseGraphEdge& edge, const Pose2& error) {
  const double c = std::cos(edge.weak_axis_yaw), s = std::sin(edge.weak_axis_yaw);
  const double along = c * error.x + s * error.y, across = -s * error.x + c * error.y;
  const double weak =
      edge.sigma_weak_translation_m > 0.0 ? edge.sigma_weak_translation_m : edge.sigma_translation_m;
  return std::sqrt(std::pow(along / weak, 2) + std::pow(across / edge.sigma_translation_m, 2) +
                   std::pow(error.yaw / edge.sigma_rotation_rad, 2));
}

// Twice round a 4 x 3 m rectangle around box a, 0.1 m per scan, turning on
// the spot in three steps at each corner.
std::vector<Pose2> LoopPath() {
  std::vector<Pose2> path;
  Pose2 pose(1.5, 1.0, 0.0);
  const double legs[] = {4.0, 3.0, 4.0, 3.0};
  for (int lap = 0; lap < 2; ++lap) {
    for (double leg : legs) {
      for (int k = 0; k < static_cast<int>(std::lround(leg / 0.1)); ++k) {
        pose = pose * Pose2(0.1, 0.0, 0.0);
        path.push_back(pose);
      }
      for (int k = 0; k < 3; ++k) {
        pose = pose * Pose2(0.0, 0.0, M_PI / 6.0);
        path.push_back(pose);
      }
    }
  }
  return path;
}

TEST(LoopClosureSearch, OffersOnlyTrueClosuresAndFindsTheReturn) {
  const mapping::OccupancyGrid room = twintag::testing::TinyRoom();
  const LaserSpec laser = twintag::testing::TinyLaser();
  const std::vector<Pose2> truth = LoopPath();
  const int n = static_cast<int>(truth.size());
  MapBuilderOptions options;
  LocalSlam local(options, laser);
  LoopClosureSearch search(options);
  PoseGraphBackend backend(options, n);
  MapBuildSummary summary;
  std::mt19937_64 rng(kSeed);
  int found = 0, within = 0;
  std::vector<double> errors_m;  // Per closure, in the order the back end holds them.
  double worst_m = 0.0, worst_rad = 0.0, worst_sigmas = 0.0;
  for (int i = 0; i < n; ++i) {
    const Scan scan = twintag::testing::SynthesizeScan(room, laser, truth[i], 0.1 * i, 0.01, &rng);
    const FilteredScan filtered = FilterScan(scan, laser, options.filter);
    Pose2 odom_delta = i == 0 ? Pose2() : truth[i - 1].inverse() * truth[i];
    odom_delta = Pose2(kOdometryScale * odom_delta.x, kOdometryScale * odom_delta.y, odom_delta.yaw);
    const LocalNode node = local.AddScan(i, filtered, odom_delta);
    backend.AddNode(i, node.local_from_base);
    if (i > 0) {
      backend.AddSequentialEdge(i, local.local_from_base(i - 1), node.local_from_base, node.matched,
                                node.matched && !node.degenerate);
    }
    if (i % options.loop.every_n_nodes != 0) continue;
    for (const FoundClosure& f :
         search.Search(i, filtered, local, backend, backend.PartOfPiece(), &summary)) {
      const Pose2 true_from_T_to = truth[f.edge.from].inverse() * truth[f.edge.to];
      const Pose2 error = true_from_T_to.inverse() * f.edge.from_T_to;
      worst_m = std::max(worst_m, std::hypot(error.x, error.y));
      worst_rad = std::max(worst_rad, std::abs(error.yaw));
      worst_sigmas = std::max(worst_sigmas, WhitenedError(f.edge, error));
      if (std::hypot(error.x, error.y) <= kClosureToleranceM) ++within;
      backend.AddLoopClosure(f.edge, f.closure, f.unapplied_travel);
      errors_m.push_back(std::hypot(error.x, error.y));
      ++found;
    }
  }
  std::printf(
      "%d nodes, %d submaps, %d searches: %d closures (%d within %.0f mm), worst %.4f m, %.4f rad, %.2f of "
      "its "
      "own sigmas off the truth\n",
      n, static_cast<int>(local.submaps().size()), summary.loop_searches, found, within,
      1e3 * kClosureToleranceM, worst_m, worst_rad, worst_sigmas);
  EXPECT_GE(found, 50);
  EXPECT_GE(within, found - 2);
  EXPECT_LT(worst_rad, kClosureToleranceRad);
  // A closure far off its own sigmas (a look-alike place) is the back end's
  // to drop: after the final optimisation every such one is rejected, and
  // almost no true one.
  backend.Optimize(n - 1, 4 * options.pose_graph.max_iterations, local.local_from_base(n - 1), &summary);
  int wrong_kept = 0, true_rejected = 0;
  for (size_t k = 0; k < errors_m.size(); ++k) {
    const bool rejected = backend.loop_closures()[k].rejected;
    wrong_kept += errors_m[k] > kClosureToleranceM && !rejected;
    true_rejected += errors_m[k] <= kClosureToleranceM && rejected;
  }
  std::printf(
      "after the final optimisation: %d wrong closures kept, %d true ones rejected (worst %.1f sigmas)\n",
      wrong_kept, true_rejected, worst_sigmas);
  EXPECT_EQ(wrong_kept, 0);
  EXPECT_LE(true_rejected, 2);
}

// A kidnap on the second lap (from node kKidnapAt on the robot drives on from
// 100 nodes back along the path; the odometry never saw the jump):
// the front end declares a break, and the piece search joins the new piece
// where it really is.
TEST(PieceJoinSearch, JoinsAKidnappedPieceWhereItReallyIs) {
  constexpr int kKidnapAt = 200, kKidnapBack = 100;
  constexpr double kJoinToleranceM = 0.042, kJoinToleranceRad = 0.006;  // Measured 27.7 mm, 0.0040 rad.
  const mapping::OccupancyGrid room = twintag::testing::TinyRoom();
  const LaserSpec laser = twintag::testing::TinyLaser();
  const std::vector<Pose2> path = LoopPath();
  const int n = static_cast<int>(path.size());
  MapBuilderOptions options;
  LocalSlam local(options, laser);
  LoopClosureSearch search(options);
  PieceJoinSearch join_search(options, &search.cache());
  PoseGraphBackend backend(options, n);
  std::mt19937_64 rng(kSeed);
  int break_at = -1, joined_at = -1, searches = 0;
  Pose2 error;
  const auto truth_at = [&](int i) { return i < kKidnapAt ? path[i] : path[i - kKidnapBack]; };
  for (int i = 0; i < n; ++i) {
    const Pose2 truth = truth_at(i);
    // The wheels measure the real motion, but not the jump.
    const Pose2 odom_delta = i == 0           ? Pose2()
                             : i == kKidnapAt ? path[i - 1].inverse() * path[i]
                                              : truth_at(i - 1).inverse() * truth;
    const Scan scan = twintag::testing::SynthesizeScan(room, laser, truth, 0.1 * i, 0.01, &rng);
    const FilteredScan filtered = FilterScan(scan, laser, options.filter);
    const LocalNode node = local.AddScan(i, filtered, odom_delta);
    backend.AddNode(i, node.local_from_base);
    if (i > 0) {
      backend.AddSequentialEdge(i, local.local_from_base(i - 1), node.local_from_base, node.matched,
                                node.matched && !node.degenerate);
    }
    if (node.break_first_node >= 0) {
      break_at = node.break_first_node;
      backend.StartPiece(node.break_first_node);
      join_search.StartPiece();
    }
    if (joined_at < 0 && backend.pieces() > 1 && !node.suspect) {
      const PieceJoin join = join_search.Search(i, filtered, local, backend, &searches);
      if (join.joined) {
        backend.MovePart(local.piece(), join.correction);
        joined_at = i;
        // The first piece's frame is the first scan's: where the truth is, seen from there.
        error = (path[0].inverse() * truth).inverse() * backend.global()[i];
      }
    }
  }
  std::printf(
      "break declared at node %d (kidnap at %d), joined at node %d after %d searches, %.4f m %.4f rad off\n",
      break_at, kKidnapAt, joined_at, searches, std::hypot(error.x, error.y), error.yaw);
  ASSERT_GE(break_at, kKidnapAt);
  ASSERT_LE(break_at, kKidnapAt + 2);
  ASSERT_GT(joined_at, break_at) << join_search.WhyApart();
  EXPECT_LT(std::hypot(error.x, error.y), kJoinToleranceM);
  EXPECT_LT(std::abs(error.yaw), kJoinToleranceRad);
}

}  // namespace
}  // namespace twintag::mapping
