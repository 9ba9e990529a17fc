#include "twintag/mapping/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace twintag::mapping {
namespace {

constexpr double kClosedLoopErrorM = 0.05;

// A 40-node square loop; odometry edges carry a heading bias.
std::vector<Pose2> SquareTruth() {
  std::vector<Pose2> poses;
  Pose2 p;
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 10; ++k) {
      poses.push_back(p);
      p = p * Pose2(1.0, 0.0, k == 9 ? M_PI / 2 : 0.0);
    }
  }
  return poses;
}

std::vector<PoseGraphEdge> DriftingChain(const std::vector<Pose2>& truth, double yaw_bias_rad) {
  std::vector<PoseGraphEdge> edges;
  for (size_t i = 1; i < truth.size(); ++i) {
    PoseGraphEdge e;
    e.from = static_cast<int>(i - 1);
    e.to = static_cast<int>(i);
    e.from_T_to = truth[i - 1].inverse() * truth[i];
    e.from_T_to.yaw += yaw_bias_rad;
    e.sigma_translation_m = 0.05;
    e.sigma_rotation_rad = 0.02;
    edges.push_back(e);
  }
  return edges;
}

std::vector<Pose2> Integrate(const std::vector<PoseGraphEdge>& chain) {
  std::vector<Pose2> poses{Pose2()};
  for (const PoseGraphEdge& e : chain) poses.push_back(poses.back() * e.from_T_to);
  return poses;
}

PoseGraphEdge Loop(const std::vector<Pose2>& truth, int from, int to) {
  PoseGraphEdge e;
  e.kind = PoseGraphEdge::Kind::kLoop;
  e.from = from;
  e.to = to;
  e.from_T_to = truth[from].inverse() * truth[to];
  e.sigma_translation_m = 0.05;
  e.sigma_rotation_rad = 0.01;
  return e;
}

TEST(PoseGraph, LoopClosureRemovesKnownDrift) {
  const auto truth = SquareTruth();
  auto edges = DriftingChain(truth, /*yaw_bias_rad=*/0.01);
  std::vector<Pose2> poses = Integrate(edges);
  const double drift = (poses.back().translation() - truth.back().translation()).norm();
  EXPECT_GT(drift, 0.5);
  edges.push_back(Loop(truth, 0, 39));
  edges.push_back(Loop(truth, 5, 35));
  const PoseGraphSummary summary = OptimizePoseGraph(&poses, edges, PoseGraphOptions());
  ASSERT_NE(summary.status, SolveStatus::kFailed) << summary.message;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i)
    worst = std::max(worst, (poses[i].translation() - truth[i].translation()).norm());
  std::printf("drift before %.3f m, worst node error after %.3f m\n", drift, worst);
  EXPECT_LT(worst, kClosedLoopErrorM + 0.1 * drift);
  EXPECT_LT((poses.back().translation() - truth.back().translation()).norm(), kClosedLoopErrorM);
}

TEST(PoseGraph, AWrongClosureIsOutvotedAndStandsOut) {
  const auto truth = SquareTruth();
  auto edges = DriftingChain(truth, 0.0);
  std::vector<Pose2> poses = Integrate(edges);
  edges.push_back(Loop(truth, 0, 39));
  edges.push_back(Loop(truth, 10, 30));
  PoseGraphEdge wrong = Loop(truth, 2, 22);
  wrong.from_T_to = wrong.from_T_to * Pose2(2.0, -1.5, 0.8);  // A confident, wrong match.
  edges.push_back(wrong);
  OptimizePoseGraph(&poses, edges, PoseGraphOptions());
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i)
    worst = std::max(worst, (poses[i].translation() - truth[i].translation()).norm());
  EXPECT_LT(worst, 0.3);                    // The map is not wrecked...
  EXPECT_GT(EdgeError(poses, wrong), 6.0);  // ...and the bad closure is flagged for removal.
  EXPECT_LT(EdgeError(poses, edges[edges.size() - 2]), 3.0);
}

// A recording cut in two by a break: no edge joins the halves, so each is
// held by its first node (the gauge of its part) and keeps its own frame; a
// loop edge between them then pulls the second into the first's frame.
TEST(PoseGraph, PartsWithoutAnEdgeBetweenThemKeepTheirFramesUntilJoined) {
  constexpr double kHeldM = 1e-9;
  const std::vector<Pose2> truth = SquareTruth();
  std::vector<PoseGraphEdge> edges = DriftingChain(truth, 0.0);
  edges.erase(edges.begin() + 19);  // The edge into node 20: the break.
  std::vector<Pose2> poses = truth;
  const Pose2 elsewhere(5.0, -3.0, 1.0);  // The second part's frame, unrelated.
  for (size_t i = 20; i < poses.size(); ++i) poses[i] = elsewhere * truth[i];
  const std::vector<Pose2> before = poses;
  const PoseGraphSummary apart = OptimizePoseGraph(&poses, edges, PoseGraphOptions(), {0, 20});
  EXPECT_NE(apart.status, SolveStatus::kFailed) << apart.message;
  for (size_t i = 0; i < poses.size(); ++i)
    EXPECT_LT((poses[i].translation() - before[i].translation()).norm(), kHeldM) << i;
  // Joined by two closures (two, so the rotation is fixed too): node 20 is
  // no longer held.
  edges.push_back(Loop(truth, 0, 25));
  edges.push_back(Loop(truth, 10, 30));
  OptimizePoseGraph(&poses, edges, PoseGraphOptions(), {0});
  for (size_t i = 0; i < poses.size(); ++i)
    EXPECT_LT((poses[i].translation() - truth[i].translation()).norm(), kClosedLoopErrorM) << i;
}

// A closure matched in a corridor knows little along it: with its sigma
// there ten times the one across, a closure 0.5 m short along the chain
// barely moves the chain's end (Gaussian fusion: 0.5 m x 0.0225 / (0.0225 +
// 0.25) = 0.04 m), while the same closure with a round sigma pulls it most
// of the way (0.45 m) and the weak one still pulls across.
TEST(PoseGraph, AClosureAlongItsWeakAxisBarelyPullsTheChain) {
  constexpr double kWeakPullM = 0.06;
  constexpr double kRoundPullM = 0.35;
  constexpr double kAcrossPulledM = 0.2;
  std::vector<Pose2> truth;
  for (int k = 0; k < 10; ++k) truth.emplace_back(k, 0.0, 0.0);
  std::vector<PoseGraphEdge> chain = DriftingChain(truth, 0.0);
  PoseGraphOptions gaussian;
  gaussian.loop_loss_scale = 1e3;  // The loss out of the way: the sigmas alone.
  auto end_after = [&](const PoseGraphEdge& closure) {
    std::vector<PoseGraphEdge> edges = chain;
    edges.push_back(closure);
    std::vector<Pose2> poses = truth;
    OptimizePoseGraph(&poses, edges, gaussian);
    return poses.back();
  };
  PoseGraphEdge short_closure = Loop(truth, 0, 9);
  short_closure.from_T_to = Pose2(8.5, 0.3, 0.0);  // 0.5 m short along, 0.3 m off across.
  short_closure.sigma_rotation_rad = 0.02;
  const Pose2 round = end_after(short_closure);
  short_closure.sigma_weak_translation_m = 10.0 * short_closure.sigma_translation_m;
  short_closure.weak_axis_yaw = 0.0;  // Along the chain, in node 9's frame.
  const Pose2 weak = end_after(short_closure);
  EXPECT_GT(9.0 - round.x, kRoundPullM);
  EXPECT_LT(9.0 - weak.x, kWeakPullM);
  EXPECT_GT(weak.y, kAcrossPulledM);
  // The whitened error weighs the axes as the residual does.
  std::vector<Pose2> poses = truth;
  EXPECT_NEAR(EdgeError(poses, short_closure), std::hypot(0.5 / 0.5, 0.3 / 0.05), 1e-9);
}

TEST(PoseGraph, DefaultsAreValid) { EXPECT_EQ(PoseGraphOptions().Check(), ""); }

}  // namespace
}  // namespace twintag::mapping
