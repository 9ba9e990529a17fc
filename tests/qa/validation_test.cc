// `twintag validate`'s checks: a consistent map and database pass, and each
// kind of damage QA must catch fails its own check (duplicate id, a tag in
// free space, a tag facing the wall, a bad pair, a loose covariance, a tag
// moved along its wall since the survey, caught only by a recording).
#include "twintag/qa/validation.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/mapping/map_io.h"
#include "twintag/qa/coverage.h"
#include "twintag/sim/simulator.h"

namespace twintag::qa {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

// A room with one box carrying a tag pair, driven past so the camera sees it.
const char* kPairWorld = R"(format: twintag-world
version: 1
name: pair
tags: {family: tag36h11, size: 0.16}
walls: [{points: [[0, 0], [8, 0], [8, 5], [0, 5]], closed: true, height: 3}]
boxes:
  - {name: a, center: [5, 2.5], size: [0.4, 1.6], height: 1.5,
     tags: [{face: back, ids: [1, 2], offsets: [-0.3, 0.3], height: 0.6}]}
robot:
  drive: diff
  start: [1.5, 2.5, 0.0]
  max_speed: 0.4
  path:
    - {to: [2.5, 2.5], yaw_deg: 0, stop: 1}
    - [2.5, 1.5]
laser: {rate: 12.5}
camera: {rate: 3}
)";

const CheckResult& Find(const ValidationReport& report, const std::string& name) {
  for (const CheckResult& c : report.checks) {
    if (c.name == name) return c;
  }
  static CheckResult missing;
  ADD_FAILURE() << "no check " << name;
  return missing;
}

class Validation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    WriteText(*dir_ / "pair.yaml", kPairWorld);
    sim::SimulateOptions options;
    options.world_file = *dir_ / "pair.yaml";
    options.out_dir = *dir_ / "dataset";
    options.seed = 5;
    options.progress = false;
    sim::RunSimulation(options);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Dataset() { return *dir_ / "dataset"; }
  // The truth database with a surveyed-looking covariance (1 mm, 0.2 deg).
  static tagdb::TagDatabase Truth() {
    tagdb::TagDatabase db = tagdb::ReadTagDatabase(Dataset() + "/truth/tags.yaml");
    for (tagdb::TagRecord& t : db.tags) {
      tagdb::Matrix6d c = tagdb::Matrix6d::Zero();
      c.diagonal() << 1e-6, 1e-6, 1e-6, 1.2e-5, 1.2e-5, 1.2e-5;
      t.covariance = c;
      t.reprojection_rms_px = 0.3;
    }
    return db;
  }
  static mapping::OccupancyGrid Map() { return mapping::ReadMap(Dataset() + "/truth/map.yaml"); }
  static TempDir* dir_;
};
TempDir* Validation::dir_ = nullptr;

TEST_F(Validation, ConsistentMapAndDatabasePass) {
  const ValidationReport report = ValidateMapAndTags(Map(), Truth(), ValidationOptions());
  for (const CheckResult& c : report.checks) {
    EXPECT_EQ(c.status, CheckStatus::kPass)
        << c.name << ": " << c.summary << " " << (c.problems.empty() ? "" : c.problems[0]);
  }
  EXPECT_TRUE(report.AllPassed());
  EXPECT_EQ(report.checks.size(), 6u);
}

TEST_F(Validation, DuplicateIdFailsTheSchema) {
  tagdb::TagDatabase db = Truth();
  db.tags.push_back(db.tags[0]);
  const ValidationReport report = ValidateMapAndTags(Map(), db, ValidationOptions());
  EXPECT_EQ(Find(report, "schema").status, CheckStatus::kFail);
  EXPECT_FALSE(report.AllPassed());
}

TEST_F(Validation, TagInFreeSpaceFailsTheBoundaryCheck) {
  tagdb::TagDatabase db = Truth();
  // 0.5 m out from its box face (the face looks along -x).
  db.tags[0].map_from_tag.translation() += 0.5 * db.tags[0].map_from_tag.linear().col(2);
  const ValidationReport report = ValidateMapAndTags(Map(), db, ValidationOptions());
  const CheckResult& c = Find(report, "tags_on_boundary");
  EXPECT_EQ(c.status, CheckStatus::kFail);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_NE(c.problems[0].find("tag " + std::to_string(db.tags[0].id)), std::string::npos) << c.problems[0];
  EXPECT_EQ(Find(report, "schema").status, CheckStatus::kPass);
}

TEST_F(Validation, TagFacingTheWallFailsTheFreeSpaceCheck) {
  tagdb::TagDatabase db = Truth();
  db.tags[1].map_from_tag.linear() =
      db.tags[1].map_from_tag.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const ValidationReport report = ValidateMapAndTags(Map(), db, ValidationOptions());
  EXPECT_EQ(Find(report, "tags_face_free_space").status, CheckStatus::kFail);
  EXPECT_EQ(Find(report, "tags_on_boundary").status, CheckStatus::kPass);
  EXPECT_EQ(Find(report, "pairs").status, CheckStatus::kFail);  // Normals now opposite.
}

TEST_F(Validation, PairsAndCovariancesHaveLimits) {
  tagdb::TagDatabase db = Truth();
  ValidationOptions options;
  options.pairs.max_distance_m = 0.5;  // The true baseline is 0.6 m.
  (*db.tags[0].covariance)(0, 0) = 0.05 * 0.05;
  const ValidationReport report = ValidateMapAndTags(Map(), db, options);
  EXPECT_EQ(Find(report, "pairs").status, CheckStatus::kFail);
  EXPECT_EQ(Find(report, "covariances").status, CheckStatus::kFail);
  db.pairs.clear();
  EXPECT_EQ(Find(ValidateMapAndTags(Map(), db, ValidationOptions()), "pairs").status, CheckStatus::kFail);
}

TEST_F(Validation, RecordingCatchesATagMovedAlongItsFace) {
  const twintag::Dataset dataset = twintag::Dataset::Load(Dataset());
  const std::vector<TimedPose3> trajectory = ReadTum(Dataset() + "/groundtruth.tum");
  ValidationOptions options;
  options.threads = 2;
  std::vector<std::string> warnings;
  const CheckResult good = CheckDatasetReprojection(dataset, trajectory, Truth(), options, &warnings);
  EXPECT_EQ(good.status, CheckStatus::kPass) << good.summary;
  ASSERT_TRUE(good.worst.has_value());
  std::printf("truth database on its own recording: %s\n", good.summary.c_str());

  tagdb::TagDatabase moved = Truth();
  // 10 cm along the face: still on the box, still facing free space.
  moved.tags[0].map_from_tag.translation() += 0.10 * moved.tags[0].map_from_tag.linear().col(0);
  EXPECT_EQ(Find(ValidateMapAndTags(Map(), moved, options), "tags_on_boundary").status, CheckStatus::kPass);
  const CheckResult bad = CheckDatasetReprojection(dataset, trajectory, moved, options, &warnings);
  EXPECT_EQ(bad.status, CheckStatus::kFail) << bad.summary;
  ASSERT_FALSE(bad.problems.empty());
  EXPECT_NE(bad.problems[0].find("tag " + std::to_string(moved.tags[0].id)), std::string::npos);
}

// Coverage of the same room: start-up works in front of the pair's face, not
// behind its box, and never without pairs.
TEST_F(Validation, CoverageIsInFrontOfThePairOnly) {
  const twintag::Dataset dataset = twintag::Dataset::Load(Dataset());
  const mapping::OccupancyGrid map = Map();
  const tagdb::TagDatabase db = Truth();
  ASSERT_EQ(db.pairs.size(), 1u);
  CoverageOptions options;
  options.cell_stride = 1;
  const CoverageResult result =
      ComputeCoverage(map, db, *dataset.camera, dataset.info.camera->base_from_camera, options);
  auto share_at = [&](double x, double y) {
    const Eigen::Vector2i cell = map.CellOf({x, y});
    return result.share[static_cast<size_t>(cell.y()) * map.width() + cell.x()];
  };
  // The box face with the tags looks along -x from x = 4.8.
  const float in_front = share_at(2.8, 2.5);
  EXPECT_GT(in_front, 0.0f);
  // Only headings that put both tags in the ~70 deg field of view count.
  EXPECT_LT(in_front, 0.3f);
  EXPECT_EQ(share_at(7.0, 2.5), 0.0f);  // Behind the box.
  EXPECT_EQ(share_at(4.6, 0.4), 0.0f);  // Beside the face, seeing it edge-on.
  EXPECT_GT(result.covered_area_m2, 2.0);
  EXPECT_LT(result.covered_area_m2, 0.6 * result.free_area_m2);  // The face sees about half the room.
  ASSERT_EQ(result.pairs.size(), 1u);
  EXPECT_DOUBLE_EQ(result.pairs[0].area_m2, result.covered_area_m2);
  std::printf("pair room: start-up from %.1f of %.1f m2, %.0f%% of headings 2 m in front of the pair\n",
              result.covered_area_m2, result.free_area_m2, 100.0 * in_front);

  tagdb::TagDatabase no_pairs = db;
  no_pairs.pairs.clear();
  const CoverageResult none =
      ComputeCoverage(map, no_pairs, *dataset.camera, dataset.info.camera->base_from_camera, options);
  EXPECT_EQ(none.covered_area_m2, 0.0);
  EXPECT_FALSE(none.warnings.empty());
}

TEST(ValidationOptions, DefaultsAreValidAndBadOnesNamed) {
  EXPECT_EQ(ValidationOptions().Check(), "");
  ValidationOptions o;
  o.max_wall_distance_m = 0.0;
  EXPECT_NE(o.Check().find("max_wall_distance_m"), std::string::npos);
  TempDir dir;
  WriteText(dir / "v.yaml", "max_wall_distance_m: 0.2\nmax_wall_distnce_m: 0.3\n");
  try {
    ReadValidationOptions(dir / "v.yaml");
    ADD_FAILURE() << "a misspelled key must be an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_wall_distnce_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twintag::qa
