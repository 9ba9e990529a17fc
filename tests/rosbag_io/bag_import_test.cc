// `twintag import rosbag` on bags written here (every bad-input case) and on
// the real Freiburg bags against the CARMEN import of the same logs.

#include "twintag/rosbag_io/bag_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bag_fixture.h"
#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/evaluation/relations.h"
#include "twintag/mapping/carmen_import.h"
#include "twintag/mapping/map_builder.h"

namespace twintag::rosbag_io {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::SyntheticBag;
using twintag::testing::TempDir;

constexpr double kStampToleranceS = 1e-6;  // The "within 1 microsecond".
constexpr double kPoseToleranceM = 1e-6;   // odom.csv keeps 6 decimals.
constexpr double kYawToleranceRad = 1e-6;
constexpr double kYamlDigits = 1e-14;  // dataset.yaml keeps 15 significant digits.

RosbagImportOptions Quiet() {
  RosbagImportOptions options;
  options.progress = false;
  return options;
}

using RunResult = twintag::testing::CommandResult;
using twintag::testing::RunCommand;

std::string Twintag() { return "'" + twintag::testing::TwintagBinary() + "'"; }

TEST(RosbagImport, ASyntheticBagBecomesItsDataset) {
  TempDir dir;
  SyntheticBag spec;
  spec.images = 5;
  WriteSyntheticBag(dir / "in.bag", spec);
  const RosbagImportSummary s = ImportRosbag(dir / "in.bag", dir / "out", Quiet());
  EXPECT_EQ(s.scans, spec.scans);
  EXPECT_EQ(s.images, 5);
  EXPECT_EQ(s.no_return_readings, 2 * spec.scans);  // +Inf and range_max per scan.
  EXPECT_EQ(s.invalid_readings, spec.scans);        // NaN per scan.
  EXPECT_EQ(s.laser_mount_source, "tf");
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_EQ(d.info.laser.beams, spec.beams);
  EXPECT_NEAR(d.info.laser.angle_min_rad, -M_PI / 2, kYamlDigits);
  EXPECT_NEAR(d.info.laser.angle_increment_rad, M_PI / (spec.beams - 1), kYamlDigits);
  EXPECT_NEAR(d.info.laser.base_from_laser.x, 0.2, 1e-12);
  EXPECT_NEAR(d.info.laser.base_from_laser.y, 0.05, 1e-12);
  EXPECT_NEAR(d.info.laser.height_m, 0.3, 1e-12);
  ASSERT_EQ(d.scans.size(), static_cast<size_t>(spec.scans));
  EXPECT_NEAR(d.scans[3].t, spec.t0 + 0.3, kStampToleranceS);
  EXPECT_TRUE(std::isinf(d.scans[3].ranges_m[0]));
  EXPECT_TRUE(std::isinf(d.scans[3].ranges_m[1]));
  EXPECT_TRUE(std::isnan(d.scans[3].ranges_m[2]));
  EXPECT_NEAR(d.scans[3].ranges_m[50], spec.Range(3, 50), 1e-4);
  ASSERT_EQ(d.odometry.size(), static_cast<size_t>(spec.scans));
  EXPECT_NEAR(d.odometry[10].odom_from_base.x, spec.X(d.odometry[10].t), kPoseToleranceM);
  EXPECT_NEAR(d.odometry[10].odom_from_base.yaw, spec.Yaw(d.odometry[10].t), kYawToleranceRad);
  ASSERT_TRUE(d.camera.has_value());
  EXPECT_DOUBLE_EQ(d.camera->fx, 50.0);
  EXPECT_DOUBLE_EQ(d.camera->distortion[0], 0.01);
  ASSERT_EQ(d.images.size(), 5u);
  EXPECT_NEAR(d.images[2].t, spec.t0 + 0.21, kStampToleranceS);
  const Eigen::Vector3d optical_axis_in_base = d.info.camera->base_from_camera.linear().col(2);
  EXPECT_NEAR(optical_axis_in_base.x(), 1.0, 1e-9);  // The camera looks forward.
}

TEST(RosbagImport, OdometryFromTheTfChainWhenThereIsNoOdometryTopic) {
  TempDir dir;
  SyntheticBag spec;
  spec.odometry_topic = false;
  WriteSyntheticBag(dir / "in.bag", spec);
  const RosbagImportSummary s = ImportRosbag(dir / "in.bag", dir / "out", Quiet());
  EXPECT_EQ(s.odom_source, "tf odom -> base_link");
  const Dataset d = Dataset::Load(dir / "out");
  ASSERT_EQ(d.odometry.size(), static_cast<size_t>(spec.scans));
  for (const OdomSample& o : d.odometry) {
    EXPECT_NEAR(o.odom_from_base.x, spec.X(o.t), kPoseToleranceM);
    EXPECT_NEAR(o.odom_from_base.yaw, spec.Yaw(o.t), kYawToleranceRad);
  }
}

TEST(RosbagImport, MountsAndTopicsCanBeGivenByHand) {
  TempDir dir;
  SyntheticBag spec;
  spec.tf_static = false;
  spec.scan_topics = {"/front/scan", "/rear/scan"};
  WriteSyntheticBag(dir / "in.bag", spec);
  RosbagImportOptions options = Quiet();
  options.scan_topic = "/rear/scan";
  options.base_from_laser = Pose2(-0.3, 0.0, M_PI);
  ImportRosbag(dir / "in.bag", dir / "out", options);
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_DOUBLE_EQ(d.info.laser.base_from_laser.x, -0.3);
  EXPECT_NEAR(d.info.laser.base_from_laser.yaw, M_PI, kYamlDigits);
}

TEST(RosbagImport, AnUpsideDownLaserIsMirroredIntoTheBaseFrame) {
  TempDir dir;
  SyntheticBag spec;
  spec.base_from_laser =
      Eigen::Translation3d(0.1, 0, 0.2) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  WriteSyntheticBag(dir / "in.bag", spec);
  const RosbagImportSummary s = ImportRosbag(dir / "in.bag", dir / "out", Quiet());
  const Dataset d = Dataset::Load(dir / "out");
  // Beam i of the laser is beam n-1-i of the dataset: the last laser beam (a real range) comes first.
  EXPECT_NEAR(d.scans[0].ranges_m[0], spec.Range(0, spec.beams - 1), 1e-4);
  EXPECT_TRUE(std::isinf(d.scans[0].ranges_m[spec.beams - 1]));
  EXPECT_FALSE(s.warnings.empty());
}

// Every bad input: exit 2 from the CLI, a message naming the bag and the
// topic or field, and no output folder.
struct BadBag {
  const char* name;
  std::function<void(SyntheticBag*)> change;
  std::string extra_flags;
  std::vector<std::string> message_parts;
};

// gtest would print the struct's bytes into every test's name in ctest's output.
void PrintTo(const BadBag& c, std::ostream* os) { *os << c.name; }

class RosbagBadInput : public ::testing::TestWithParam<BadBag> {};

TEST_P(RosbagBadInput, ExitsTwoNamingBagAndTopicAndWritesNothing) {
  const BadBag& c = GetParam();
  TempDir dir;
  SyntheticBag spec;
  spec.images = 2;
  c.change(&spec);
  WriteSyntheticBag(dir / "in.bag", spec);
  const RunResult r = RunCommand(Twintag() + " import rosbag '" + (dir / "in.bag") + "' --out '" +
                                 (dir / "out") + "' --quiet " + c.extra_flags);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir / "in.bag"), std::string::npos) << r.output;
  for (const std::string& part : c.message_parts)
    EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "in.bag") << "left behind: " << entry.path();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RosbagBadInput,
    ::testing::Values(
        BadBag{
            "NoLaserScan", [](SyntheticBag* s) { s->scan_topics.clear(); }, "", {"no sensor_msgs/LaserScan"}},
        BadBag{"TwoLaserScans",
               [](SyntheticBag* s) {
                 s->scan_topics = {"/a/scan", "/b/scan"};
               },
               "",
               {"/a/scan", "/b/scan", "--scan-topic"}},
        BadBag{"UnsupportedEncoding",
               [](SyntheticBag* s) { s->image_encoding = "bayer_rggb8"; },
               "",
               {"/camera/image_raw", "bayer_rggb8"}},
        BadBag{"UnsupportedDistortion",
               [](SyntheticBag* s) { s->distortion_model = "equidistant"; },
               "",
               {"/camera/camera_info", "equidistant"}},
        BadBag{"RationalPolynomialWithK4",
               [](SyntheticBag* s) { s->distortion_model = "rational_polynomial"; },
               "",
               {"/camera/camera_info", "rational_polynomial"}},
        BadBag{"NoLaserTransform",
               [](SyntheticBag* s) { s->tf_static = false; },
               "",
               {"base_link -> laser", "/scan", "--base-from-laser"}},
        BadBag{"ScanFrameNotInTree",
               [](SyntheticBag* s) { s->tf_laser_frame = "base_laser"; },
               "",
               {"base_link -> laser", "/scan", "base_laser"}},
        BadBag{"ImagesWithoutCameraInfo",
               [](SyntheticBag* s) { s->camera_info = false; },
               "",
               {"/camera/image_raw", "CameraInfo", "--camera-yaml"}},
        BadBag{"NamedTopicMissing", [](SyntheticBag*) {}, "--scan-topic /nope", {"/nope", "/scan"}},
        BadBag{"NamedTopicWrongType",
               [](SyntheticBag*) {},
               "--scan-topic /odom",
               {"/odom", "nav_msgs/Odometry"}},
        BadBag{"NoOdometryAtAll",
               [](SyntheticBag* s) {
                 s->odometry_topic = false;
                 s->odometry_tf = false;
               },
               "",
               {"no odometry", "--odom-topic"}}),
    [](const ::testing::TestParamInfo<BadBag>& p) { return std::string(p.param.name); });

TEST(RosbagImport, NotABagAndATruncatedBagAreRefused) {
  TempDir dir;
  twintag::testing::WriteText(dir / "text.bag", "this is not a bag\n");
  RunResult r = RunCommand(Twintag() + " import rosbag '" + (dir / "text.bag") + "' --out '" + (dir / "a") +
                           "' --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("text.bag"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "a"));

  WriteSyntheticBag(dir / "full.bag", SyntheticBag());
  const std::string full = ReadText(dir / "full.bag");
  for (const double fraction : {0.95, 0.5, 0.02}) {
    const std::string cut = dir / "cut.bag";
    std::ofstream(cut, std::ios::binary) << full.substr(0, static_cast<size_t>(full.size() * fraction));
    r = RunCommand(Twintag() + " import rosbag '" + cut + "' --out '" + (dir / "b") + "' --quiet");
    EXPECT_EQ(r.exit_code, 2) << fraction << ": " << r.output;
    EXPECT_NE(r.output.find("cut.bag"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "b"));
  }
  r = RunCommand(Twintag() + " import rosbag '" + (dir / "missing.bag") + "' --out '" + (dir / "c") +
                 "' --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// roscpp resizes a vector to the length a message declares before checking
// the bytes are there: a LaserScan declaring 2^30 ranges must be refused, not
// allocated (4 GB zero-filled).
TEST(RosbagImport, ALyingVectorLengthIsRefusedWithoutAllocatingIt) {
  TempDir dir;
  SyntheticBag spec;
  spec.scans = 3;
  WriteSyntheticBag(dir / "in.bag", spec);
  std::string bytes = ReadText(dir / "in.bag");
  // range_max (30.0f) then the ranges' uint32 length (spec.beams), little-endian.
  const float range_max = 30.0f;
  const uint32_t beams = static_cast<uint32_t>(spec.beams), lie = 1u << 30;
  std::string pattern(reinterpret_cast<const char*>(&range_max), 4);
  pattern.append(reinterpret_cast<const char*>(&beams), 4);
  const size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at + 4, 4, std::string(reinterpret_cast<const char*>(&lie), 4));
  std::ofstream(dir / "lying.bag", std::ios::binary) << bytes;
  try {
    ImportRosbag(dir / "lying.bag", dir / "out", Quiet());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("topic /scan"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lying.bag"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The same log as a bag and as CARMEN: ranges bit-identical (as written),
// stamps within 1 us, the same odometry. The bag's own beam geometry is kept.
void ExpectSameAsCarmen(const std::string& bag, const std::string& log, double expected_increment) {
  TempDir dir;
  const RosbagImportSummary s = ImportRosbag(bag, dir / "bag", Quiet());
  mapping::ImportCarmen(log, dir / "carmen", mapping::CarmenImportOptions());
  EXPECT_EQ(ReadText(dir / "bag/scans.csv"), ReadText(dir / "carmen/scans.csv"));
  const Dataset from_bag = Dataset::Load(dir / "bag");
  const Dataset from_log = Dataset::Load(dir / "carmen");
  ASSERT_EQ(from_bag.scans.size(), from_log.scans.size());
  for (size_t i = 0; i < from_bag.scans.size(); ++i) {
    ASSERT_NEAR(from_bag.scans[i].t, from_log.scans[i].t, kStampToleranceS) << i;
  }
  ASSERT_EQ(from_bag.odometry.size(), from_log.odometry.size());
  for (size_t i = 0; i < from_bag.odometry.size(); ++i) {
    ASSERT_NEAR(from_bag.odometry[i].t, from_log.odometry[i].t, kStampToleranceS) << i;
    ASSERT_NEAR(from_bag.odometry[i].odom_from_base.x, from_log.odometry[i].odom_from_base.x,
                kPoseToleranceM);
    ASSERT_NEAR(from_bag.odometry[i].odom_from_base.y, from_log.odometry[i].odom_from_base.y,
                kPoseToleranceM);
    ASSERT_NEAR(
        std::remainder(from_bag.odometry[i].odom_from_base.yaw - from_log.odometry[i].odom_from_base.yaw,
                       2 * M_PI),
        0.0, kYawToleranceRad);
  }
  EXPECT_NEAR(from_bag.info.laser.angle_increment_rad, expected_increment, kYamlDigits);
  EXPECT_NEAR(from_bag.info.laser.angle_min_rad, -M_PI / 2, kYamlDigits);
  std::printf("%s: %d scans, %ld no-return, %ld invalid, increment pi/%.3f\n", bag.c_str(), s.scans,
              s.no_return_readings, s.invalid_readings, M_PI / s.angle_increment_rad);
}

TEST(RosbagImport, RealAcesBagMatchesItsCarmenLog) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real bags skipped";
  // The bag declares 180 beams over 180 deg: pi/179, not CARMEN's pi/180.
  ExpectSameAsCarmen(shared + "/freiburg/bags/aces.orig.bag", shared + "/freiburg/aces.clf.gz", M_PI / 179);
}

TEST(RosbagImport, RealCsailBagMatchesItsCarmenLog) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real bags skipped";
  ExpectSameAsCarmen(shared + "/freiburg/bags/mit-csail.orig.bag", shared + "/freiburg/mit-csail.clf",
                     M_PI / 360);
}

// The ACES bag has a 3 s gap in its scans at t = 610 s, across which the
// odometry turned 1.23 rad; with the bag's own beam geometry (pi/179) the
// scans after it fit the submaps at 0.36-0.40 against a median of 0.73, a
// run of misfits as after a kidnap. It is a gap the odometry crossed: new
// submaps there, no break (before: a break at 613 s, the 540 s before it
// kept apart as ambiguous). The stretch 540-700 s, mapped in about 2 s.
TEST(RosbagImport, RealAcesBagGapInItsScansIsNotABreak) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real bags skipped";
  TempDir dir;
  ImportRosbag(shared + "/freiburg/bags/aces.orig.bag", dir / "bag", Quiet());
  Dataset dataset = Dataset::Load(dir / "bag");
  constexpr double kFromS = 540.0, kToS = 700.0, kGapEndS = 613.0;
  auto outside = [&](double t) { return t < kFromS || t > kToS; };
  dataset.scans.erase(std::remove_if(dataset.scans.begin(), dataset.scans.end(),
                                     [&](const Scan& scan) { return outside(scan.t); }),
                      dataset.scans.end());
  dataset.odometry.erase(std::remove_if(dataset.odometry.begin(), dataset.odometry.end(),
                                        [&](const OdomSample& o) { return outside(o.t); }),
                         dataset.odometry.end());
  const mapping::MapBuildResult map = mapping::BuildMap(dataset, mapping::MapBuilderOptions());
  EXPECT_EQ(map.summary.breaks, 0);
  EXPECT_EQ(map.trajectory.size(), dataset.scans.size());
  ASSERT_EQ(map.summary.gap_restarts_t.size(), 1u);
  EXPECT_GT(map.summary.gap_restarts_t[0], kGapEndS);
  EXPECT_LT(map.summary.gap_restarts_t[0], kGapEndS + 5.0);
}

// The criterion: the bag's dataset maps to the CARMEN dataset's
// relations error within 2%. Measured: 0.0288 vs 0.0288 m (2026-12-24; it
// was 0.0360 vs 0.0358 before the mapper's later changes); the map builder is
// deterministic, so this does not flicker, but it is sensitive: the bag's
// float beam angles taken literally (2e-8 rad off) once moved it by 1%.
constexpr double kSameMappingRelativeTolerance = 0.02;

TEST(RosbagImport, RealCsailBagMapsLikeItsCarmenLog) {
  const std::string shared = twintag::testing::SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real bags skipped";
  if (std::getenv("TWINTAG_SKIP_SLOW_TESTS")) GTEST_SKIP() << "TWINTAG_SKIP_SLOW_TESTS is set";
  TempDir dir;
  ImportRosbag(shared + "/freiburg/bags/mit-csail.orig.bag", dir / "bag", Quiet());
  mapping::ImportCarmen(shared + "/freiburg/mit-csail.clf", dir / "carmen", mapping::CarmenImportOptions());
  const auto relations = evaluation::ReadRelations(shared + "/freiburg/mit-csail.relations");
  double error_m[2] = {0.0, 0.0};
  const char* names[2] = {"bag", "carmen"};
  for (int i = 0; i < 2; ++i) {
    const mapping::MapBuildResult map =
        mapping::BuildMap(Dataset::Load(dir / names[i]), mapping::MapBuilderOptions());
    error_m[i] = evaluation::EvaluateRelations(map.trajectory, relations, {}).trans_mean_m;
  }
  std::printf("CSAIL relations error: bag %.5f m, CARMEN %.5f m (%+.2f%%)\n", error_m[0], error_m[1],
              100.0 * (error_m[0] / error_m[1] - 1.0));
  EXPECT_NEAR(error_m[0], error_m[1], kSameMappingRelativeTolerance * error_m[1]);
}

}  // namespace
}  // namespace twintag::rosbag_io
