// The map builder's back end (mapping/src/pose_graph_backend.h): how far the
// graph lets a node's estimate have drifted from other scans, which sizes
// the loop search's window.
#include "pose_graph_backend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {
namespace {

constexpr double kTravelToleranceM = 1e-9;
constexpr double kPerRad = 1.0;
constexpr double kUnconstrainedFactor = 5.0;
constexpr double kNoBound = 1e9;

// Eleven nodes a metre apart along x; the scan of node 5 did not fix its
// motion (held along a corridor, or odometry only).
class Chain : public ::testing::Test {
 protected:
  Chain() : backend_(options_, 11) {
    for (int k = 0; k <= 10; ++k) {
      backend_.AddNode(k, Pose(k));
      if (k > 0) backend_.AddSequentialEdge(k, Pose(k - 1), Pose(k), true, k != 5);
    }
  }
  static Pose2 Pose(int k) { return Pose2(k, 0.0, 0.0); }
  double Travel(int from, int first, int last, double max_travel = kNoBound) const {
    return backend_.TravelTo(from, {{first, last}}, max_travel, kPerRad, kUnconstrainedFactor)[0];
  }
  void AddClosure(int from, int to, double unapplied_travel) {
    PoseGraphEdge edge;
    edge.kind = PoseGraphEdge::Kind::kLoop;
    edge.from = from;
    edge.to = to;
    edge.from_T_to = Pose(from).inverse() * Pose(to);
    edge.sigma_translation_m = options_.loop.sigma_translation_m;
    edge.sigma_rotation_rad = options_.loop.sigma_rotation_rad;
    backend_.AddLoopClosure(edge, {to, from, 1.0, false, false}, unapplied_travel);
  }

  MapBuilderOptions options_;
  PoseGraphBackend backend_;
};

TEST_F(Chain, TravelIsTheMetresDrivenWithUnfixedMotionCountedMore) {
  EXPECT_NEAR(Travel(10, 9, 9), 1.0, kTravelToleranceM);
  // Nine constrained edges and node 5's, weighted.
  EXPECT_NEAR(Travel(10, 0, 0), 9.0 + kUnconstrainedFactor, kTravelToleranceM);
  // The nearest node of the range: node 4.
  EXPECT_NEAR(Travel(10, 2, 4), 5.0 + kUnconstrainedFactor, kTravelToleranceM);
  EXPECT_NEAR(Travel(0, 10, 10), 9.0 + kUnconstrainedFactor, kTravelToleranceM);
  EXPECT_EQ(Travel(10, 0, 0, 3.0), std::numeric_limits<double>::infinity());
  // Several ranges at once.
  const std::vector<double> both =
      backend_.TravelTo(10, {{8, 8}, {0, 1}}, kNoBound, kPerRad, kUnconstrainedFactor);
  EXPECT_NEAR(both[0], 2.0, kTravelToleranceM);
  EXPECT_NEAR(both[1], 8.0 + kUnconstrainedFactor, kTravelToleranceM);
}

TEST_F(Chain, AClosureIsAShortcutAtItsUnappliedTravelUntilOptimised) {
  constexpr double kUnapplied = 2.5;
  AddClosure(0, 10, kUnapplied);
  EXPECT_NEAR(Travel(10, 0, 0), kUnapplied, kTravelToleranceM);
  EXPECT_NEAR(Travel(9, 0, 0), 1.0 + kUnapplied, kTravelToleranceM);
  MapBuildSummary summary;
  backend_.Optimize(10, options_.pose_graph.max_iterations, Pose(10), &summary);
  EXPECT_EQ(summary.loops_rejected, 0);
  EXPECT_NEAR(Travel(10, 0, 0), 0.0, kTravelToleranceM);
  EXPECT_NEAR(Travel(9, 1, 1), 2.0, kTravelToleranceM);  // 9 -> 10 -> 0 -> 1.
}

TEST_F(Chain, ABreakCutsTheTravel) {
  backend_.StartPiece(6);
  EXPECT_EQ(Travel(10, 0, 0), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(Travel(10, 6, 6), 4.0, kTravelToleranceM);
}

TEST(PoseGraphBackendTurns, ATurnCountsAsTravel) {
  const MapBuilderOptions options;
  PoseGraphBackend backend(options, 2);
  const Pose2 turned(0.0, 0.0, 1.5);
  backend.AddNode(0, Pose2());
  backend.AddNode(1, turned);
  backend.AddSequentialEdge(1, Pose2(), turned, true, true);
  EXPECT_NEAR(backend.TravelTo(1, {{0, 0}}, kNoBound, 2.0, 1.0)[0], 3.0, kTravelToleranceM);
}

// The window's and the front end's turn keys, read and checked.
TEST(PoseGraphBackendOptions, WindowAndTurnKeysAreReadAndChecked) {
  twintag::testing::TempDir dir;
  twintag::testing::WriteText(
      dir / "o.yaml",
      "loop_search: {window_base: 0.5, window_per_m: 0.02, travel_unconstrained_factor: 3,"
      " ambiguity_ratio: 2, max_weak_sigma_factor: 4}\nlocal_search: {prior_turn_scale: 0.1}\n");
  const MapBuilderOptions o = ReadMapBuilderOptions(dir / "o.yaml");
  EXPECT_EQ(o.loop.window_base_m, 0.5);
  EXPECT_EQ(o.loop.window_per_m, 0.02);
  EXPECT_EQ(o.loop.travel_unconstrained_factor, 3.0);
  EXPECT_EQ(o.loop.ambiguity_ratio, 2.0);  // > 1: no ambiguity test.
  EXPECT_EQ(o.local.prior_turn_scale_rad, 0.1);
  EXPECT_EQ(o.loop.max_weak_sigma_factor, 4.0);
  for (const char* bad :
       {"loop_search: {window_bas: 1}\n", "loop_search: {window_base: 0}\n",
        "loop_search: {travel_unconstrained_factor: 0.5}\n", "local_search: {max_angular_window: 0.1}\n",
        "local_search: {prior_turn_scale: -1}\n", "loop_search: {max_weak_sigma_factor: 0.5}\n"}) {
    twintag::testing::WriteText(dir / "bad.yaml", bad);
    EXPECT_THROW(ReadMapBuilderOptions(dir / "bad.yaml"), InputError) << bad;
  }
}

}  // namespace
}  // namespace twintag::mapping
