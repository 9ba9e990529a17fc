#include "twintag/tagdb/survey.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "testing/temp_dir.h"
#include "twintag/common/angles.h"
#include "twintag/common/errors.h"
#include "twintag/sim/simulator.h"
#include "twintag/tagdb/bundle_adjustment.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {
namespace {

CameraModel C920() {
  CameraModel c;
  c.width = 1280;
  c.height = 720;
  c.fx = c.fy = 906.0;
  c.cx = 639.5;
  c.cy = 359.5;
  c.distortion = {0.09, -0.2, 0.0008, -0.0005, 0.08};
  return c;
}

// A tag on a wall facing -x (its z axis), centre at (x, y, z).
Eigen::Isometry3d WallTag(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d r;
  r << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  t.linear() = r;
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

// A camera at (x, y, 0.45) looking along +x, turned by yaw.
Eigen::Isometry3d MapFromCamera(double x, double y, double yaw) {
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // Columns: optical x, y, z in base.
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix() * optical;
  m.translation() = Eigen::Vector3d(x, y, 0.45);
  return m;
}

CornerObservation Observe(int id, const Eigen::Isometry3d& map_from_tag,
                          const Eigen::Isometry3d& map_from_camera, const CameraModel& camera,
                          double noise_px, std::mt19937_64* rng) {
  CornerObservation o;
  o.tag_id = id;
  o.map_from_camera = map_from_camera;
  const auto corners = TagCornersInTag(0.16);
  std::normal_distribution<double> n(0.0, noise_px);
  for (int k = 0; k < 4; ++k) {
    o.corners_px[k] = *camera.Project(map_from_camera.inverse() * map_from_tag * corners[k]);
    if (noise_px > 0.0) o.corners_px[k] += Eigen::Vector2d(n(*rng), n(*rng));
  }
  return o;
}

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& pose, double metres, double radians) {
  Eigen::Isometry3d p = pose;
  p.translation() += Eigen::Vector3d(metres, -metres, 0.5 * metres);
  p.linear() = Eigen::AngleAxisd(radians, Eigen::Vector3d(1, 2, 3).normalized()).matrix() * p.linear();
  return p;
}

TEST(BundleAdjustment, GradientCheckOfTheCornerCost) {
  const CameraModel camera = C920();
  const Eigen::Isometry3d tag = WallTag(3.0, 0.2, 0.6);
  std::mt19937_64 rng(1);
  const CornerObservation o = Observe(0, tag, MapFromCamera(0.5, 0.0, 0.1), camera, 0.5, &rng);
  std::unique_ptr<ceres::CostFunction> cost(
      CreateCornerCostForTest(o, Perturb(tag, 0.02, 0.03), 0.16, camera));
  const double delta[6] = {0.001, -0.002, 0.003, 0.01, -0.02, 0.005};
  const double* parameters[] = {delta};
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(cost.get(), no_manifolds, numeric);
  // No ProbeResults out here: its Eigen matrices are allocated inside the
  // prebuilt Ceres library and would be freed by this (sanitized) binary,
  // whose Eigen allocator expects its own aligned headers.
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, nullptr));
}

// Perturbed tags come back to the truth; an outlier detection is rejected;
// more views shrink the covariance.
// Two tags 0.6 m apart on one face, seen from one side only at 3-5 m: alone
// each tag's yaw is loose; the coplanar-face prior fixes it. A face with a
// 3 cm step between its tags, seen from both sides (so each tag's normal is
// known well enough to tell), is not flat: the prior is dropped for it. Seen
// from one side only, such a step is indistinguishable from a yaw error.
TEST(BundleAdjustment, FacePriorTightensTheNormalsOfAFlatFaceOnly) {
  const CameraModel camera = C920();
  constexpr double kNoisePx = 0.3;
  for (const double step_m : {0.0, 0.03}) {
    std::mt19937_64 rng(21);
    std::map<int, Eigen::Isometry3d> truth = {{0, WallTag(5.0, -0.3, 0.6)},
                                              {1, WallTag(5.0 + step_m, 0.3, 0.6)}};
    std::vector<CornerObservation> observations;
    for (int v = 0; v < 12; ++v) {
      // Flat: one side only. Step: views from -1.5 to +1.5 m across the face.
      const double y = step_m == 0.0 ? -0.5 + 0.02 * v : -1.5 + 0.27 * v;
      const Eigen::Isometry3d camera_pose =
          MapFromCamera(2.0 + 0.1 * v, y, std::atan2(-y, 5.0 - 2.0 - 0.1 * v));
      for (const auto& [id, pose] : truth)
        observations.push_back(Observe(id, pose, camera_pose, camera, kNoisePx, &rng));
    }
    std::map<int, Eigen::Isometry3d> initial;
    std::map<int, double> sizes;
    for (const auto& [id, pose] : truth) {
      initial[id] = Perturb(pose, 0.02, 0.03);
      sizes[id] = 0.16;
    }
    BundleAdjustmentSummary s = AdjustTags(observations, initial, sizes, camera, {});
    ASSERT_EQ(s.status, BundleStatus::kOk);
    auto normal_error_deg = [&](const BundleAdjustmentSummary& summary) {
      double worst = 0.0;
      for (const TagEstimate& e : summary.tags) {
        const double c = e.map_from_tag.linear().col(2).dot(truth.at(e.id).linear().col(2));
        worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi);
      }
      return worst;
    };
    const double alone = normal_error_deg(s);
    const double sigma_alone = std::sqrt(s.tags[0].covariance(5, 5));
    const FaceAdjustmentSummary faces = AdjustFaces(observations, {{0, 1}}, camera, {}, {}, &s);
    EXPECT_EQ(faces.faces, 1);
    const double joint = normal_error_deg(s);
    std::printf(
        "step %.2f m: worst normal error alone %.3f deg, with the face prior %.3f deg (%d of %d kept)\n",
        step_m, alone, joint, faces.faces_adjusted, faces.faces);
    if (step_m == 0.0) {
      EXPECT_EQ(faces.faces_adjusted, 1);
      EXPECT_LT(joint, 0.25 * alone);
      EXPECT_LT(joint, 1.0);  // What is left is the tilt about the baseline.
      EXPECT_LT(std::sqrt(s.tags[0].covariance(5, 5)), sigma_alone);  // Yaw about the vertical shrinks.
    } else {
      EXPECT_EQ(faces.faces_disagreeing, 1);
      ASSERT_EQ(faces.notes.size(), 1u);
      EXPECT_NE(faces.notes[0].find("not flat"), std::string::npos);
      EXPECT_EQ(joint, alone);  // The per-tag solution is kept.
    }
  }
}

// A camera mounted 2 cm forward and 1 cm left of where the dataset says:
// refining the mounting with the tags brings it back and the tags with it.
TEST(BundleAdjustment, RefinesAWrongCameraMounting) {
  const CameraModel camera = C920();
  std::mt19937_64 rng(4);
  Eigen::Isometry3d nominal = Eigen::Isometry3d::Identity();
  nominal.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // Optical axes in base.
  nominal.translation() = Eigen::Vector3d(0.15, 0.0, 0.45);
  Eigen::Isometry3d actual = nominal;
  actual.translation() += Eigen::Vector3d(0.02, 0.01, 0.0);
  // Tags on the four walls of a 10 x 8 m room, the robot driving a loop.
  std::map<int, Eigen::Isometry3d> truth;
  int id = 0;
  for (double y : {2.0, 4.0, 6.0}) {
    truth[id++] = WallTag(10.0, y, 0.6);  // Faces -x.
    Eigen::Isometry3d west = WallTag(0.0, y, 0.6);
    west.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).matrix() * west.linear();  // Faces +x.
    truth[id++] = west;
  }
  std::vector<CornerObservation> observations;
  int image = 0;
  for (int v = 0; v < 80; ++v) {
    const double a = 2.0 * kPi * v / 80.0;
    Eigen::Isometry3d map_from_base = Eigen::Isometry3d::Identity();
    const double yaw = a + kPi / 2.0;  // Driving counter-clockwise round (5, 4).
    map_from_base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    map_from_base.translation() = Eigen::Vector3d(5.0 + 3.0 * std::cos(a), 4.0 + 2.0 * std::sin(a), 0.0);
    for (const double look : {-0.9, 0.0, 0.9}) {  // The robot turns its camera toward both walls.
      Eigen::Isometry3d turned = map_from_base;
      turned.linear() = Eigen::AngleAxisd(yaw + look, Eigen::Vector3d::UnitZ()).matrix();
      ++image;
      for (const auto& [tag_id, pose] : truth) {
        const Eigen::Isometry3d camera_from_tag = (turned * actual).inverse() * pose;
        if (camera_from_tag.translation().z() < 0.5 || camera_from_tag.linear()(2, 2) > -0.3) continue;
        CornerObservation o = Observe(tag_id, pose, turned * actual, camera, 0.2, &rng);
        if (!camera.Contains(o.corners_px[0]) || !camera.Contains(o.corners_px[2])) continue;
        o.image = image;
        o.map_from_base = turned;
        o.map_from_camera = turned * nominal;  // What the dataset says.
        observations.push_back(o);
      }
    }
  }
  ASSERT_GT(observations.size(), 100u);
  std::map<int, Eigen::Isometry3d> initial(truth.begin(), truth.end());
  std::map<int, double> sizes;
  for (const auto& entry : truth) sizes[entry.first] = 0.16;
  BundleAdjustmentOptions bundle;
  bundle.outlier_rms_px = 50.0;  // The wrong mounting is not an outlier.
  BundleAdjustmentSummary s = AdjustTags(observations, initial, sizes, camera, bundle);
  ASSERT_EQ(s.status, BundleStatus::kOk);
  auto worst_error = [&]() {
    double worst = 0.0;
    for (const TagEstimate& e : s.tags) {
      worst = std::max(worst, (e.map_from_tag.translation() - truth.at(e.id).translation()).norm());
    }
    return worst;
  };
  const double before = worst_error();
  CameraRefinementOptions options;
  options.refine_extrinsics = true;
  const CameraRefinementSummary refined = RefineCameras(observations, nominal, camera, bundle, options, &s);
  ASSERT_TRUE(refined.ran) << refined.message;
  const Eigen::Vector3d mount_error = refined.base_from_camera.translation() - actual.translation();
  std::printf(
      "%zu detections: worst tag error %.1f mm before, %.1f mm after; mounting error (%.1f, %.1f, %.1f) mm; "
      "RMS %.3f -> %.3f px\n",
      observations.size(), 1e3 * before, 1e3 * worst_error(), 1e3 * mount_error.x(), 1e3 * mount_error.y(),
      1e3 * mount_error.z(), refined.rms_before_px, refined.rms_after_px);
  constexpr double kMountTolerance = 0.003;  // m, in the floor plane.
  EXPECT_LT(mount_error.head<2>().norm(), kMountTolerance);
  EXPECT_LT(worst_error(), 0.3 * before);
  EXPECT_LT(refined.rms_after_px, refined.rms_before_px);
}

TEST(BundleAdjustment, RecoversPerturbedTagsAndRejectsOutliers) {
  const CameraModel camera = C920();
  std::mt19937_64 rng(7);
  const std::map<int, Eigen::Isometry3d> truth = {
      {0, WallTag(4.0, -0.4, 0.6)}, {1, WallTag(4.0, 0.4, 0.6)}, {2, WallTag(4.0, 1.5, 1.0)}};
  std::vector<CornerObservation> observations;
  for (int v = 0; v < 30; ++v) {
    const Eigen::Isometry3d camera_pose = MapFromCamera(0.5 + 0.08 * v, -0.6 + 0.05 * v, -0.25 + 0.02 * v);
    for (const auto& [id, pose] : truth) {
      const int views_of_two = 6;  // Tag 2 is seen less: its covariance must be larger.
      if (id == 2 && v >= views_of_two) continue;
      observations.push_back(Observe(id, pose, camera_pose, camera, 0.2, &rng));
    }
  }
  observations[5].corners_px[2] += Eigen::Vector2d(25.0, -10.0);  // A bad detection of tag 1 or 2.
  const int outlier_id = observations[5].tag_id;
  std::map<int, Eigen::Isometry3d> initial;
  std::map<int, double> sizes;
  for (const auto& [id, pose] : truth) {
    initial[id] = Perturb(pose, 0.05, 0.08);
    sizes[id] = 0.16;
  }
  const BundleAdjustmentSummary s = AdjustTags(observations, initial, sizes, camera, {});
  ASSERT_EQ(s.status, BundleStatus::kOk) << s.message;
  ASSERT_EQ(s.tags.size(), 3u);
  EXPECT_TRUE(s.rejected[5]);
  EXPECT_EQ(s.detections_rejected, 1);
  constexpr double kPositionTolerance = 0.003;  // m: tags 0 and 1, 30 views with 0.2 px noise at 1-4 m.
  constexpr double kRotationTolerance = 0.01;   // rad.
  constexpr double kChi2Dof6 = 22.5;            // 99.9% quantile: the error is within its covariance.
  for (const TagEstimate& e : s.tags) {
    const Eigen::Isometry3d& t = truth.at(e.id);
    const Eigen::Vector3d dt = t.translation() - e.map_from_tag.translation();  // truth = est + dt
    const Eigen::AngleAxisd dr(t.linear() *
                               e.map_from_tag.linear().transpose());  // Left error: truth = Exp(r) est.
    if (e.id != 2) {
      EXPECT_LT(dt.norm(), kPositionTolerance) << e.id;
      EXPECT_LT(dr.angle(), kRotationTolerance) << e.id;
    }
    ASSERT_TRUE(e.has_covariance);
    Eigen::Matrix<double, 6, 1> error;
    error << dt, dr.angle() * dr.axis();
    EXPECT_LT(error.dot(e.covariance.inverse() * error), kChi2Dof6)
        << e.id << " error " << error.transpose() << " sigma "
        << e.covariance.diagonal().cwiseSqrt().transpose();
    EXPECT_LT(e.rms_px, 0.4);
  }
  EXPECT_EQ(s.tags[outlier_id].detections_rejected, 1);
  EXPECT_GT(s.tags[2].covariance.trace(), 2.0 * s.tags[0].covariance.trace());
}

TEST(Pairs, CoplanarNeighboursOnly) {
  std::vector<TagRecord> tags(5);
  const std::vector<Eigen::Isometry3d> poses = {WallTag(4.0, -0.4, 0.6), WallTag(4.0, 0.4, 0.6),
                                                WallTag(4.0, 3.0, 0.6),    // Same wall, too far.
                                                WallTag(4.3, 3.6, 0.6),    // Parallel, another plane.
                                                WallTag(4.0, 0.45, 0.6)};  // Too close to tag 1.
  for (int i = 0; i < 5; ++i) {
    tags[i].id = 10 + i;
    tags[i].map_from_tag = poses[i];
  }
  const std::vector<std::pair<int, int>> pairs = FindPairs(tags, {});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(10, 11));
  EXPECT_EQ(pairs[1], std::make_pair(10, 14));
  // A tag at 90 degrees on the same corner is not a pair.
  tags.resize(2);
  tags[1].map_from_tag.linear() =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).matrix() * tags[0].map_from_tag.linear();
  EXPECT_TRUE(FindPairs(tags, {}).empty());
}

// A short simulated recording, surveyed with the true trajectory as the
// camera path: every tag seen within millimetres, pairs as in the world.
TEST(Survey, SimulatedFactoryRecording) {
  twintag::testing::TempDir dir;
  sim::SimulateOptions sim_options;
  sim_options.world_file = twintag::testing::SourceDir() + "/data/worlds/factory.yaml";
  sim_options.variant = "fast";
  sim_options.out_dir = dir / "factory";
  sim_options.progress = false;
  sim::RunSimulation(sim_options);
  const Dataset dataset = Dataset::Load(dir / "factory");
  SurveyOptions options;
  options.progress = false;
  const SurveyResult r = RunSurvey(dataset, *dataset.groundtruth, options);
  const TagDatabase truth = ReadTagDatabase(dir / "factory/truth/tags.yaml");
  ASSERT_GE(r.database.tags.size(), 8u);
  double sum_sq = 0.0, worst = 0.0, worst_normal_deg = 0.0;
  for (const TagRecord& t : r.database.tags) {
    const TagRecord* g = truth.Find(t.id);
    ASSERT_NE(g, nullptr) << t.id;
    const double e = (t.map_from_tag.translation() - g->map_from_tag.translation()).norm();
    sum_sq += e * e;
    worst = std::max(worst, e);
    const double c = t.map_from_tag.linear().col(2).dot(g->map_from_tag.linear().col(2));
    worst_normal_deg = std::max(worst_normal_deg, std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi);
    EXPECT_TRUE(t.covariance.has_value());
  }
  std::printf(
      "factory fast, true trajectory: %zu tags, centre RMS %.1f mm, max %.1f mm, worst normal %.2f deg\n",
      r.database.tags.size(), 1e3 * std::sqrt(sum_sq / r.database.tags.size()), 1e3 * worst,
      worst_normal_deg);
  // Measured 1.7 mm RMS, 3.6 mm max, 0.22 deg; bounds ~50% above (the survey
  // issue's targets were 5 mm, 15 mm and 0.5 deg).
  constexpr double kMaxNormalDeg = 0.33;
  EXPECT_LT(worst_normal_deg, kMaxNormalDeg);
  const double rms = std::sqrt(sum_sq / r.database.tags.size());
  constexpr double kMaxRmsM = 0.0026, kMaxWorstM = 0.0054;
  EXPECT_LT(rms, kMaxRmsM);
  EXPECT_LT(worst, kMaxWorstM);
  for (const auto& p : r.database.pairs) {
    EXPECT_NE(std::find(truth.pairs.begin(), truth.pairs.end(), p), truth.pairs.end())
        << p.first << "," << p.second;
  }
  EXPECT_GE(r.database.pairs.size(), 4u);
  // A trajectory that covers no image is an error, not a silent guess.
  std::vector<TimedPose3> late = {{1e6, Eigen::Isometry3d::Identity()},
                                  {1e6 + 1, Eigen::Isometry3d::Identity()}};
  EXPECT_THROW(RunSurvey(dataset, late, options), InputError);
  // No camera, an unknown family: errors naming dataset.yaml's key.
  Dataset no_camera = dataset;
  no_camera.camera.reset();
  no_camera.info.camera.reset();
  EXPECT_THROW(RunSurvey(no_camera, *dataset.groundtruth, options), InputError);
  Dataset odd_family = dataset;
  odd_family.info.tags->family = "tag99h99";
  try {
    RunSurvey(odd_family, *dataset.groundtruth, options);
    ADD_FAILURE() << "accepted an unknown family";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tags.family"), std::string::npos) << e.what();
  }
  // Tags seen too rarely are left out with a named warning.
  options.min_detections = 12;
  const SurveyResult strict = RunSurvey(dataset, *dataset.groundtruth, options);
  EXPECT_GT(strict.summary.tags_left_out, 0);
  bool named = false;
  for (const std::string& w : strict.summary.warnings)
    named = named || w.find("left out") != std::string::npos;
  EXPECT_TRUE(named);
  // With min_detections above every count, every tag is left out, each named.
  options.min_detections = 1000;
  EXPECT_THROW(RunSurvey(dataset, *dataset.groundtruth, options), JobError);
}

}  // namespace
}  // namespace twintag::tagdb
