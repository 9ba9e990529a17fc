#include "twintag/localization/tag_fix.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "twintag/localization/tag_measurement.h"

namespace twintag::localization {
namespace {

constexpr double kExact = 1e-9;

// A camera 0.15 m ahead of base_link at 0.45 m, optical axis forward.
Eigen::Isometry3d BaseFromCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z = base x, optical x = -base y.
  t.linear() = r;
  t.translation() = Eigen::Vector3d(0.15, 0.0, 0.45);
  return t;
}

// Tags on a wall facing -x at x = wall_x, at the given y positions.
tagdb::TagDatabase Wall(double wall_x, const std::vector<double>& ys, int first_id = 0) {
  tagdb::TagDatabase db;
  Eigen::Matrix3d r;
  r << 0, 0, -1, -1, 0, 0, 0, 1, 0;  // tag z (out of face) = -x, tag x = -y, tag y = z.
  for (size_t i = 0; i < ys.size(); ++i) {
    tagdb::TagRecord t;
    t.id = first_id + static_cast<int>(i);
    t.map_from_tag.linear() = r;
    t.map_from_tag.translation() = Eigen::Vector3d(wall_x, ys[i], 0.6);
    db.tags.push_back(t);
  }
  return db;
}

TagObservation Observe(const tagdb::TagRecord& tag, const Pose2& map_from_base,
                       const TagMeasurementModel& model, std::mt19937_64* rng = nullptr,
                       double rotation_sigma_scale = 1.0) {
  TagObservation o;
  o.id = tag.id;
  o.base_from_tag = map_from_base.ToIsometry3().inverse() * tag.map_from_tag;
  const Eigen::Isometry3d base_from_camera = BaseFromCamera();
  o.camera_in_base = base_from_camera.translation();
  const Eigen::Vector3d in_camera = base_from_camera.inverse() * o.base_from_tag.translation();
  o.distance_m = in_camera.norm();
  const Eigen::Matrix3d r = base_from_camera.linear();
  const double side_px = 906.0 * 0.16 / o.distance_m;
  o.position_covariance =
      r * model.PositionCovarianceInCamera(in_camera, 906.0, side_px, 0.0, tagdb::CornerMethod::kEdges) *
      r.transpose();
  o.rotation_sigma_rad = model.RotationSigma(o.distance_m, 906.0, 0.16) * rotation_sigma_scale;
  if (rng) {
    const Eigen::Matrix3d l = o.position_covariance.llt().matrixL();
    std::normal_distribution<double> n(0.0, 1.0);
    o.base_from_tag.translation() += l * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
    const Eigen::Vector3d w = o.rotation_sigma_rad * Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
    o.base_from_tag.linear() =
        o.base_from_tag.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).matrix();
  }
  return o;
}

double PositionError(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(DualTagFix, ExactMeasurementsGiveTheTruePose) {
  const tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
  const TagMeasurementModel model;
  for (const Pose2 truth : {Pose2(1.0, 0.2, 0.1), Pose2(3.0, -0.5, -0.3), Pose2(2.0, 0.0, 0.0)}) {
    const TagFix fix =
        DualTagFix(Observe(db.tags[0], truth, model), Observe(db.tags[1], truth, model), db, {});
    ASSERT_TRUE(fix.ok()) << fix.reason;
    EXPECT_NEAR(fix.map_from_base.x, truth.x, kExact);
    EXPECT_NEAR(fix.map_from_base.y, truth.y, kExact);
    EXPECT_NEAR(fix.map_from_base.yaw, truth.yaw, kExact);
    EXPECT_EQ(fix.method, TagFixMethod::kDual);
  }
}

TEST(DualTagFix, IgnoresTheMeasuredTagRotation) {
  const tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
  const Pose2 truth(2.0, 0.1, 0.05);
  TagObservation a = Observe(db.tags[0], truth, {});
  TagObservation b = Observe(db.tags[1], truth, {});
  a.base_from_tag.linear() =
      a.base_from_tag.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).matrix();
  const TagFix fix = DualTagFix(a, b, db, {});
  ASSERT_TRUE(fix.ok());
  EXPECT_NEAR(fix.map_from_base.yaw, truth.yaw, kExact);
  EXPECT_GT(PositionError(SingleTagFix(a, db).map_from_base, truth), 0.3);  // The baseline is fooled.
}

TEST(DualTagFix, HandlesTheDegenerateCases) {
  const TagMeasurementModel model;
  const Pose2 truth(1.0, 0.0, 0.0);
  {  // Too close together.
    const tagdb::TagDatabase db = Wall(5.0, {0.0, 0.05});
    const TagFix fix =
        DualTagFix(Observe(db.tags[0], truth, model), Observe(db.tags[1], truth, model), db, {});
    EXPECT_EQ(fix.status, TagFixStatus::kRejected);
    EXPECT_NE(fix.reason.find("min_baseline"), std::string::npos) << fix.reason;
  }
  {  // In line with the camera: one tag behind the other (seen past its edge).
    tagdb::TagDatabase db = Wall(5.0, {0.0, 0.0});
    db.tags[1].map_from_tag.translation().x() = 6.0;
    const TagFix fix =
        DualTagFix(Observe(db.tags[0], truth, model), Observe(db.tags[1], truth, model), db, {});
    EXPECT_EQ(fix.status, TagFixStatus::kAmbiguous) << fix.reason;
  }
  {  // One tag not in the database.
    const tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
    TagObservation b = Observe(db.tags[1], truth, model);
    b.id = 77;
    const TagFix fix = DualTagFix(Observe(db.tags[0], truth, model), b, db, {});
    EXPECT_EQ(fix.status, TagFixStatus::kTooFewTags);
    EXPECT_NE(fix.reason.find("77"), std::string::npos);
  }
  {  // A tag moved after the survey: the baselines disagree.
    tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
    const TagObservation a = Observe(db.tags[0], truth, model);
    const TagObservation b = Observe(db.tags[1], truth, model);
    db.tags[1].map_from_tag.translation().y() += 0.5;
    const TagFix fix = DualTagFix(a, b, db, {});
    EXPECT_EQ(fix.status, TagFixStatus::kRejected);
    EXPECT_NE(fix.reason.find("moved"), std::string::npos) << fix.reason;
  }
}

// Mean NEES of fixes from `trials` noisy sightings of `db` from `truth`.
template <typename Fix>
double MeanNees(const tagdb::TagDatabase& db, const Pose2& truth, int trials, uint64_t seed, Fix fix_of) {
  const TagMeasurementModel model;
  std::mt19937_64 rng(seed);
  double nees = 0.0;
  for (int i = 0; i < trials; ++i) {
    std::vector<TagObservation> seen;
    for (const tagdb::TagRecord& t : db.tags) seen.push_back(Observe(t, truth, model, &rng));
    const TagFix fix = fix_of(seen);
    EXPECT_TRUE(fix.ok()) << fix.reason;
    const Eigen::Vector3d e(fix.map_from_base.x - truth.x, fix.map_from_base.y - truth.y,
                            NormalizeAngle(fix.map_from_base.yaw - truth.yaw));
    nees += e.dot(fix.covariance.inverse() * e);
  }
  return nees / trials;
}

// The covariance is honest: the normalized estimation error squared of
// (x, y, yaw) averages its dimension, 3, over many noisy trials.
TEST(DualTagFix, CovarianceIsConsistentWithTheErrors) {
  const tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
  const double nees =
      MeanNees(db, Pose2(2.5, 0.2, 0.15), 4000, 7,
               [&](const std::vector<TagObservation>& seen) { return DualTagFix(seen[0], seen[1], db, {}); });
  // Standard error of the mean of chi2(3) over 4000 trials is 0.04.
  constexpr double kNeesTolerance = 0.25;
  EXPECT_NEAR(nees, 3.0, kNeesTolerance);
}

// From 8 m a pair 0.6 m apart measures yaw to about 0.02 rad; the arc that
// error swings the robot through bows by millimetres, far beyond the tags'
// lateral precision (0.02 mm). The sigma-point covariance keeps it honest
// where a first-order one does not (measured with the Jacobian instead: 30.4
// for the pair; 2.4 for four tags over 1.8 m, whose yaw is better; sigma
// points: 3.00 and 2.77).
constexpr double kFarMinNees = 2.0;
constexpr double kFarMaxNees = 4.0;

TEST(DualTagFix, CovarianceStaysConsistentFromFarAway) {
  const tagdb::TagDatabase db = Wall(8.3, {-0.3, 0.3});
  const double nees =
      MeanNees(db, Pose2(0.0, 0.4, 0.1), 4000, 11,
               [&](const std::vector<TagObservation>& seen) { return DualTagFix(seen[0], seen[1], db, {}); });
  std::printf("dual at 8 m: mean NEES %.2f\n", nees);
  EXPECT_GT(nees, kFarMinNees);
  EXPECT_LT(nees, kFarMaxNees);
}

TEST(MultiTagFix, CovarianceStaysConsistentFromFarAway) {
  const tagdb::TagDatabase db = Wall(8.3, {-0.9, -0.3, 0.3, 0.9});
  const double nees =
      MeanNees(db, Pose2(0.0, 0.4, 0.1), 2000, 12,
               [&](const std::vector<TagObservation>& seen) { return MultiTagFix(seen, db, {}); });
  std::printf("multi at 8 m: mean NEES %.2f\n", nees);
  EXPECT_GT(nees, kFarMinNees);
  EXPECT_LT(nees, kFarMaxNees);
}

TEST(MultiTagFix, ExactMeasurementsAndOutlierRejection) {
  tagdb::TagDatabase db = Wall(5.0, {-1.2, -0.4, 0.4, 1.2});
  const TagMeasurementModel model;
  const Pose2 truth(1.5, 0.3, -0.2);
  std::vector<TagObservation> seen;
  for (const tagdb::TagRecord& t : db.tags) seen.push_back(Observe(t, truth, model));
  TagFix fix = MultiTagFix(seen, db, {});
  ASSERT_TRUE(fix.ok()) << fix.reason;
  EXPECT_NEAR(fix.map_from_base.x, truth.x, kExact);
  EXPECT_NEAR(fix.map_from_base.y, truth.y, kExact);
  EXPECT_NEAR(fix.map_from_base.yaw, truth.yaw, kExact);
  EXPECT_EQ(fix.tags_used.size(), 4u);
  // Tag 2 moved by 1 m after the survey: rejected, the rest still exact.
  db.tags[2].map_from_tag.translation().y() += 1.0;
  fix = MultiTagFix(seen, db, {});
  ASSERT_TRUE(fix.ok()) << fix.reason;
  EXPECT_EQ(fix.tags_rejected, std::vector<int>({2}));
  EXPECT_NEAR(PositionError(fix.map_from_base, truth), 0.0, kExact);
}

TEST(MultiTagFix, MoreTagsShrinkTheCovariance) {
  const tagdb::TagDatabase db = Wall(5.0, {-1.2, -0.4, 0.4, 1.2});
  const Pose2 truth(1.5, 0.0, 0.0);
  std::vector<TagObservation> seen;
  for (const tagdb::TagRecord& t : db.tags) seen.push_back(Observe(t, truth, {}));
  const TagFix pair = DualTagFix(seen[1], seen[2], db, {});
  const TagFix all = MultiTagFix(seen, db, {});
  ASSERT_TRUE(pair.ok() && all.ok());
  EXPECT_LT(all.covariance.trace(), pair.covariance.trace());
  EXPECT_LT(all.covariance(2, 2), 0.5 * pair.covariance(2, 2));  // Wider baseline, better yaw.
}

// Under independent corner noise the single-tag error grows with distance
// (the rotation error times the lever arm); the dual-tag error grows too
// (depth error across a short baseline). Which grows faster depends on how
// correlated the two tags' errors are: the rendered `distance` experiment
// measures it; here, both must match their covariances.
TEST(TagFixes, ErrorsGrowWithDistanceAsTheirCovariancesSay) {
  const tagdb::TagDatabase db = Wall(6.0, {-0.3, 0.3});
  const TagMeasurementModel model;
  std::mt19937_64 rng(3);
  const auto stats = [&](double distance, bool dual, double* predicted) {
    const Pose2 truth(6.0 - 0.15 - distance, 0.0, 0.0);
    double sum_sq = 0.0;
    *predicted = 0.0;
    constexpr int kTrials = 2000;
    for (int i = 0; i < kTrials; ++i) {
      const TagObservation a = Observe(db.tags[0], truth, model, &rng);
      const TagObservation b = Observe(db.tags[1], truth, model, &rng);
      const TagFix fix = dual ? DualTagFix(a, b, db, {}) : SingleTagFix(a, db);
      sum_sq += std::pow(PositionError(fix.map_from_base, truth), 2);
      *predicted += fix.covariance(0, 0) + fix.covariance(1, 1);
    }
    *predicted = std::sqrt(*predicted / kTrials);
    return std::sqrt(sum_sq / kTrials);
  };
  double p_single_1, p_single_5, p_dual_1, p_dual_5;
  const double single_1 = stats(1.0, false, &p_single_1), single_5 = stats(5.0, false, &p_single_5);
  const double dual_1 = stats(1.0, true, &p_dual_1), dual_5 = stats(5.0, true, &p_dual_5);
  EXPECT_GT(single_5, 4.0 * single_1);
  EXPECT_GT(dual_5, dual_1);
  constexpr double kRmsTolerance = 0.15;  // Relative: predicted vs measured RMS position error.
  for (const auto& [measured, predicted] : {std::pair{single_1, p_single_1}, std::pair{single_5, p_single_5},
                                            std::pair{dual_1, p_dual_1}, std::pair{dual_5, p_dual_5}}) {
    EXPECT_NEAR(measured, predicted, kRmsTolerance * predicted);
  }
}

TEST(BestTagFix, NeedsTwoTags) {
  const tagdb::TagDatabase db = Wall(5.0, {-0.4, 0.4});
  EXPECT_EQ(BestTagFix({}, db, {}).status, TagFixStatus::kTooFewTags);
  EXPECT_EQ(BestTagFix({Observe(db.tags[0], Pose2(), {})}, db, {}).status, TagFixStatus::kTooFewTags);
  EXPECT_TRUE(BestTagFix({Observe(db.tags[0], Pose2(), {}), Observe(db.tags[1], Pose2(), {})}, db, {}).ok());
}

}  // namespace
}  // namespace twintag::localization
