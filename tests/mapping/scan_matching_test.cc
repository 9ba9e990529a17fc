// The front end's pieces on synthetic scans of a known room: the grid, the
// preprocessing, and both matchers recovering a known offset.

#include "twintag/mapping/scan_matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "twintag/mapping/fast_correlative_matcher.h"
#include "twintag/mapping/probability_grid.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {
namespace {

// The correlative search moves in whole cells (0.05 m) and steps of one cell
// of arc. The refinement is limited by the grid: walls on cell boundaries
// (the worst case) bias the occupied band by up to half a cell.
constexpr double kCoarseTranslationM = 0.05;
constexpr double kCoarseRotationRad = 0.015;
constexpr double kRefinedTranslationM = 0.02;
constexpr double kRefinedTranslationOnBoundariesM = 0.03;
constexpr double kRefinedRotationRad = 0.006;

// A 10 x 6 m room with a 1 x 1 m pillar and a slanted panel, as segments,
// shifted by `offset` (walls at arbitrary positions, or on cell boundaries).
struct Segment {
  Eigen::Vector2d a, b;
};
std::vector<Segment> Room(const Eigen::Vector2d& offset) {
  std::vector<Segment> room = {{{0, 0}, {10, 0}}, {{10, 0}, {10, 6}}, {{10, 6}, {0, 6}},
                               {{0, 6}, {0, 0}},  {{6, 2}, {7, 2}},   {{7, 2}, {7, 3}},
                               {{7, 3}, {6, 3}},  {{6, 3}, {6, 2}},   {{2, 4}, {3.5, 5.2}}};
  for (Segment& s : room) {
    s.a += offset;
    s.b += offset;
  }
  return room;
}

// A 360-beam scan of the room from map_from_base, with Gaussian range noise.
Scan ScanRoom(const std::vector<Segment>& room, const Pose2& map_from_base, double noise_m,
              std::mt19937_64& rng, LaserSpec* laser) {
  laser->beams = 360;
  laser->angle_min_rad = -M_PI;
  laser->angle_increment_rad = 2.0 * M_PI / 360;
  laser->range_min_m = 0.05;
  laser->range_max_m = 30.0;
  std::normal_distribution<double> noise(0.0, noise_m);
  Scan scan;
  for (int i = 0; i < laser->beams; ++i) {
    const double bearing = map_from_base.yaw + laser->BearingOf(i);
    const Eigen::Vector2d d(std::cos(bearing), std::sin(bearing)), o = map_from_base.translation();
    double best = INFINITY;
    for (const Segment& s : room) {
      const Eigen::Vector2d e = s.b - s.a, w = s.a - o;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    scan.ranges_m.push_back(static_cast<float>(best + noise(rng)));
  }
  return scan;
}

TEST(ProbabilityGrid, HitsBecomeOccupiedAndRaysFree) {
  ProbabilityGrid grid;
  for (int i = 0; i < 10; ++i) grid.InsertScan({{2.0f, 0.02f}}, {}, {0.02f, 0.02f});
  EXPECT_GT(grid.Probability(grid.CellOf({2.0f, 0.02f})), 0.6f);
  EXPECT_LT(grid.Probability(grid.CellOf({1.0f, 0.02f})), 0.45f);
  EXPECT_FALSE(grid.IsKnown(grid.CellOf({1.0f, 3.0f})));
  const OccupancyGrid exported = grid.ToOccupancyGrid();
  const Eigen::Vector2i cell = exported.CellOf({2.0, 0.02});
  EXPECT_TRUE(exported.IsOccupied(cell.x(), cell.y()));
}

TEST(ScanPreprocessing, DropsInvalidKeepsMissesAndDownsamples) {
  LaserSpec laser;
  laser.beams = 5;
  laser.angle_min_rad = 0.0;
  laser.angle_increment_rad = 1e-4;  // Five returns within a millimetre of each other.
  laser.range_max_m = 30.0;
  Scan scan;
  scan.ranges_m = {2.0f, 2.0f, NAN, INFINITY, 0.01f};
  ScanFilterOptions options;
  const FilteredScan filtered = FilterScan(scan, laser, options);
  EXPECT_EQ(filtered.hits_in_base.size(), 1u);  // Two returns, one voxel.
  EXPECT_EQ(filtered.misses_in_base.size(), 1u);
  EXPECT_EQ(filtered.invalid_beams, 2);
  EXPECT_NEAR(filtered.misses_in_base[0].norm(), options.missing_data_ray_length_m, 1e-3);
}

class ScanMatchingTest : public ::testing::TestWithParam<bool> {};

TEST_P(ScanMatchingTest, CorrelativeThenCeresRecoverAKnownOffset) {
  const bool walls_on_cell_boundaries = GetParam();
  const auto room = Room(walls_on_cell_boundaries ? Eigen::Vector2d(0, 0) : Eigen::Vector2d(0.0123, 0.0311));
  std::mt19937_64 rng(21);
  LaserSpec laser;
  const Pose2 reference(3.0, 2.5, 0.3);
  const ScanFilterOptions filter;
  const FilteredScan reference_scan = FilterScan(ScanRoom(room, reference, 0.0, rng, &laser), laser, filter);
  ProbabilityGrid grid;
  std::vector<Eigen::Vector2f> hits, misses;
  for (const auto& p : reference_scan.hits_in_base)
    hits.push_back((reference * p.cast<double>()).cast<float>());
  for (int i = 0; i < 5; ++i) grid.InsertScan(hits, misses, reference.translation().cast<float>());

  const Pose2 truth(3.12, 2.43, 0.36);  // 0.14 m and 3.4 deg from the reference.
  const FilteredScan scan = FilterScan(ScanRoom(room, truth, 0.01, rng, &laser), laser, filter);
  const MatchResult coarse =
      MatchCorrelative(grid, scan.hits_in_base, reference, CorrelativeMatcherOptions());
  ASSERT_EQ(coarse.status, MatchStatus::kOk) << coarse.message;
  EXPECT_LT((coarse.map_from_base.translation() - truth.translation()).norm(), kCoarseTranslationM);
  EXPECT_LT(std::abs(NormalizeAngle(coarse.map_from_base.yaw - truth.yaw)), kCoarseRotationRad);

  // As in the front end: start at the correlative result, held by the prediction.
  const MatchResult fine =
      RefineMatch(grid, scan.hits_in_base, coarse.map_from_base, reference, CeresMatcherOptions());
  ASSERT_EQ(fine.status, MatchStatus::kOk) << fine.message;
  const double error_m = (fine.map_from_base.translation() - truth.translation()).norm();
  std::printf("walls on cell boundaries: %d; coarse error %.4f m, refined error %.4f m / %.5f rad\n",
              walls_on_cell_boundaries, (coarse.map_from_base.translation() - truth.translation()).norm(),
              error_m, std::abs(NormalizeAngle(fine.map_from_base.yaw - truth.yaw)));
  EXPECT_LT(error_m, walls_on_cell_boundaries ? kRefinedTranslationOnBoundariesM : kRefinedTranslationM);
  EXPECT_LT(std::abs(NormalizeAngle(fine.map_from_base.yaw - truth.yaw)), kRefinedRotationRad);
  EXPECT_GT(fine.score, coarse.score - 0.05);
}

INSTANTIATE_TEST_SUITE_P(WallPlacement, ScanMatchingTest, ::testing::Bool());

TEST(FastCorrelativeMatcher, BranchAndBoundFindsALargeOffset) {
  const auto room = Room(Eigen::Vector2d(0.0123, 0.0311));
  std::mt19937_64 rng(5);
  LaserSpec laser;
  const ScanFilterOptions filter;
  ProbabilityGrid grid;
  // A submap built from three viewpoints.
  for (const Pose2& view : {Pose2(2.0, 2.0, 0.0), Pose2(5.0, 1.5, 1.0), Pose2(8.5, 4.5, 2.5)}) {
    const FilteredScan s = FilterScan(ScanRoom(room, view, 0.005, rng, &laser), laser, filter);
    std::vector<Eigen::Vector2f> hits;
    for (const auto& p : s.hits_in_base) hits.push_back((view * p.cast<double>()).cast<float>());
    for (int k = 0; k < 4; ++k) grid.InsertScan(hits, {}, view.translation().cast<float>());
  }
  const Pose2 truth(4.2, 3.9, -0.7);
  const FilteredScan scan = FilterScan(ScanRoom(room, truth, 0.01, rng, &laser), laser, filter);
  const Pose2 guess = truth * Pose2(1.3, -1.1, 0.25);  // 1.7 m and 14 deg off.
  const FastCorrelativeMatcher matcher(grid, 7);
  FastMatcherOptions options;
  options.linear_window_m = 3.0;
  options.angular_window_rad = 0.4;
  options.min_score = 0.5;  // Four insertions per view: cells reach p = 0.69 at most.
  const MatchResult found = matcher.Match(scan.hits_in_base, guess, options);
  ASSERT_EQ(found.status, MatchStatus::kOk) << found.message;
  EXPECT_LT((found.map_from_base.translation() - truth.translation()).norm(), kCoarseTranslationM);
  EXPECT_LT(std::abs(NormalizeAngle(found.map_from_base.yaw - truth.yaw)), kCoarseRotationRad);
  // Branch and bound returns the exhaustive search's optimum.
  CorrelativeMatcherOptions exhaustive;
  exhaustive.linear_window_m = 3.0;
  exhaustive.angular_window_rad = 0.4;
  exhaustive.translation_prior_sigma_m = 1e6;  // Flat prior: compare raw scores.
  exhaustive.rotation_prior_sigma_rad = 1e6;
  const MatchResult brute = MatchCorrelative(grid, scan.hits_in_base, guess, exhaustive);
  EXPECT_NEAR(found.score, brute.score, 0.01);
  // A scan from elsewhere does not reach the minimum score.
  options.min_score = 0.9;
  EXPECT_EQ(matcher.Match(scan.hits_in_base, guess, options).status, MatchStatus::kLowScore);
}

// The whole grid at every rotation, and the best other place: in a room with
// 180-degree symmetry the scan fits its mirror image as well as its true
// place; in the room with the slanted panel, no second place comes close.
TEST(FastCorrelativeMatcher, RunnerUpNamesASecondPlaceOnlyWhereThereIsOne) {
  constexpr double kSymmetricRatio = 0.98;  // Measured 0.997.
  // Measured 0.89: the rectangle of walls is most of the scan, and fits
  // both ways; the pillar and the panel make the difference.
  constexpr double kAsymmetricRatio = 0.91;
  const Eigen::Vector2d offset(0.0123, 0.0311);
  std::vector<Segment> symmetric = {{{0, 0}, {10, 0}}, {{10, 0}, {10, 6}}, {{10, 6}, {0, 6}},
                                    {{0, 6}, {0, 0}},  {{2, 1}, {3, 1}},   {{3, 1}, {3, 2}},
                                    {{7, 5}, {8, 5}},  {{7, 4}, {7, 5}}};
  for (Segment& seg : symmetric) {
    seg.a += offset;
    seg.b += offset;
  }
  struct Case {
    std::vector<Segment> room;
    bool ambiguous;
  };
  for (const Case& c : {Case{symmetric, true}, Case{Room(offset), false}}) {
    std::mt19937_64 rng(8);
    LaserSpec laser;
    const ScanFilterOptions filter;
    ProbabilityGrid grid;
    for (const Pose2& view : {Pose2(2.0, 3.0, 0.0), Pose2(5.0, 1.5, 1.0), Pose2(8.0, 3.0, 2.5)}) {
      const FilteredScan s = FilterScan(ScanRoom(c.room, view, 0.005, rng, &laser), laser, filter);
      std::vector<Eigen::Vector2f> hits;
      for (const auto& p : s.hits_in_base) hits.push_back((view * p.cast<double>()).cast<float>());
      for (int k = 0; k < 4; ++k) grid.InsertScan(hits, {}, view.translation().cast<float>());
    }
    const Pose2 truth(3.6, 2.2, 0.4);
    const FilteredScan scan = FilterScan(ScanRoom(c.room, truth, 0.01, rng, &laser), laser, filter);
    FastMatcherOptions whole;
    whole.linear_window_m = 5.5;
    whole.angular_window_rad = M_PI;
    whole.min_score = 0.3;
    const FastCorrelativeMatcher matcher(grid, 7);
    const RunnerUpMatch m =
        matcher.MatchWithRunnerUp(scan.hits_in_base, Pose2(5.0, 3.0, 0.0), whole, 1.0, 0.5);
    ASSERT_EQ(m.best.status, MatchStatus::kOk) << m.best.message;
    ASSERT_TRUE(m.has_runner_up);
    const double ratio = m.runner_up_score / m.best.score;
    std::printf("%s room: best %.3f at (%.2f, %.2f, %.2f), runner-up %.3f at (%.2f, %.2f, %.2f)\n",
                c.ambiguous ? "symmetric" : "asymmetric", m.best.score, m.best.map_from_base.x,
                m.best.map_from_base.y, m.best.map_from_base.yaw, m.runner_up_score,
                m.runner_up_grid_from_base.x, m.runner_up_grid_from_base.y, m.runner_up_grid_from_base.yaw);
    if (c.ambiguous) {
      EXPECT_GT(ratio, kSymmetricRatio);
      // The two places: the truth and its image by the half turn about the
      // room's centre.
      const Pose2 image(10.0 + 2 * offset.x() - truth.x, 6.0 + 2 * offset.y() - truth.y,
                        NormalizeAngle(truth.yaw + M_PI));
      for (const Pose2& place : {m.best.map_from_base, m.runner_up_grid_from_base}) {
        const double to_truth = (place.translation() - truth.translation()).norm();
        const double to_image = (place.translation() - image.translation()).norm();
        EXPECT_LT(std::min(to_truth, to_image), kCoarseTranslationM * 2);
      }
    } else {
      EXPECT_LT(ratio, kAsymmetricRatio);
      EXPECT_LT((m.best.map_from_base.translation() - truth.translation()).norm(), kCoarseTranslationM);
      EXPECT_LT(std::abs(NormalizeAngle(m.best.map_from_base.yaw - truth.yaw)), kCoarseRotationRad);
    }
  }
}

// Two long parallel walls: the scan says nothing along the corridor. The fit
// holds that direction at the prior (the odometry) and still finds the
// across-corridor offset and the heading; in the room it holds nothing.
TEST(ScanMatching, RefinementHoldsACorridorsAxisAtThePrior) {
  constexpr double kHeldM = 1e-3;  // Along the held axis, which is x to within its estimate.
  const std::vector<Segment> corridor = {{{-40.0, 0.0123}, {40.0, 0.0123}},
                                         {{-40.0, 2.0311}, {40.0, 2.0311}}};
  std::mt19937_64 rng(4);
  LaserSpec laser;
  const ScanFilterOptions filter;
  ProbabilityGrid grid;
  // Scans every 0.25 m down the corridor, near returns only: even walls, as
  // a drive down a corridor leaves them.
  for (double x = -6.0; x <= 6.0; x += 0.25) {
    const Pose2 view(x, 1.0, 0.0);
    FilteredScan s = FilterScan(ScanRoom(corridor, view, 0.005, rng, &laser), laser, filter);
    std::vector<Eigen::Vector2f> hits;
    for (const auto& p : s.hits_in_base) {
      if (p.norm() < 3.0f) hits.push_back((view * p.cast<double>()).cast<float>());
    }
    for (int k = 0; k < 3; ++k) grid.InsertScan(hits, {}, view.translation().cast<float>());
  }
  const Pose2 truth(0.3, 1.1, 0.05);
  FilteredScan scan = FilterScan(ScanRoom(corridor, truth, 0.005, rng, &laser), laser, filter);
  std::vector<Eigen::Vector2f> near;
  for (const auto& p : scan.hits_in_base) {
    if (p.norm() < 6.0f) near.push_back(p);
  }
  const Pose2 prior = truth * Pose2(0.25, 0.0, 0.0);  // The odometry, 0.25 m ahead.
  const Pose2 initial(prior.x, truth.y + 0.04, truth.yaw + 0.02);
  CeresMatcherOptions options;
  const MatchResult held = RefineMatch(grid, near, initial, prior, options);
  ASSERT_EQ(held.status, MatchStatus::kOk) << held.message;
  std::printf("corridor: ratio %.4f at (%.3f, %.3f, %.3f), prior (%.3f, %.3f)\n", held.information_ratio,
              held.map_from_base.x, held.map_from_base.y, held.map_from_base.yaw, prior.x, prior.y);
  EXPECT_TRUE(held.held_degenerate);
  EXPECT_LT(held.information_ratio, options.hold_degenerate_ratio);
  EXPECT_NEAR(held.map_from_base.x, prior.x, kHeldM);
  EXPECT_NEAR(held.map_from_base.y, truth.y, kRefinedTranslationM);
  EXPECT_NEAR(held.map_from_base.yaw, truth.yaw, kRefinedRotationRad);
  // The room constrains both directions: nothing is held.
  const auto room = Room(Eigen::Vector2d(0.0123, 0.0311));
  ProbabilityGrid room_grid;
  const Pose2 view(4.0, 3.0, 0.2);
  const FilteredScan s = FilterScan(ScanRoom(room, view, 0.005, rng, &laser), laser, filter);
  std::vector<Eigen::Vector2f> hits;
  for (const auto& p : s.hits_in_base) hits.push_back((view * p.cast<double>()).cast<float>());
  for (int k = 0; k < 4; ++k) room_grid.InsertScan(hits, {}, view.translation().cast<float>());
  const MatchResult free =
      RefineMatch(room_grid, s.hits_in_base, view * Pose2(0.03, -0.02, 0.01), view, options);
  EXPECT_FALSE(free.held_degenerate);
  EXPECT_GT(free.information_ratio, options.hold_degenerate_ratio);
}

TEST(ScanMatching, FeaturelessInputKeepsThePrior) {
  ProbabilityGrid grid;
  const Pose2 prior(1.0, 2.0, 0.5);
  const MatchResult few = MatchCorrelative(grid, {{1.0f, 0.0f}}, prior, CorrelativeMatcherOptions());
  EXPECT_EQ(few.status, MatchStatus::kTooFewPoints);
  std::vector<Eigen::Vector2f> points(50, Eigen::Vector2f(1.0f, 0.0f));
  const MatchResult empty_map = MatchCorrelative(grid, points, prior, CorrelativeMatcherOptions());
  EXPECT_EQ(empty_map.status, MatchStatus::kLowScore);
  EXPECT_DOUBLE_EQ(empty_map.map_from_base.x, prior.x);
}

TEST(ScanMatching, DefaultOptionsAreValid) {
  EXPECT_EQ(CorrelativeMatcherOptions().Check(), "");
  EXPECT_EQ(CeresMatcherOptions().Check(), "");
  EXPECT_EQ(ProbabilityGridOptions().Check(), "");
  EXPECT_EQ(ScanFilterOptions().Check(), "");
}

}  // namespace
}  // namespace twintag::mapping
