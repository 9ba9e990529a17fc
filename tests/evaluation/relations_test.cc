#include "twintag/evaluation/relations.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/carmen_import.h"

namespace twintag::evaluation {
namespace {

using twintag::testing::SharedDataDir;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

std::vector<TimedPose2> Square() {
  return {{1.0, {0, 0, 0}}, {2.0, {1, 0, M_PI / 2}}, {3.0, {1, 1, M_PI}}, {4.0, {0, 1, -M_PI / 2}}};
}

Relation Between(const std::vector<TimedPose2>& poses, int a, int b) {
  Relation r;
  r.t1 = poses[a].t;
  r.t2 = poses[b].t;
  r.t1_from_t2 = poses[a].pose.inverse() * poses[b].pose;
  return r;
}

TEST(Relations, ExactTrajectoryScoresZeroAndAnOffsetScoresItself) {
  const auto truth = Square();
  const std::vector<Relation> relations{Between(truth, 0, 1), Between(truth, 1, 2), Between(truth, 0, 3)};
  const RelationsResult exact = EvaluateRelations(truth, relations, {});
  EXPECT_EQ(exact.relations, 3);
  EXPECT_NEAR(exact.trans_mean_m, 0.0, 1e-12);
  EXPECT_NEAR(exact.rot_mean_deg, 0.0, 1e-9);

  auto estimate = truth;
  estimate[3].pose = estimate[3].pose * Pose2(0.1, 0.0, 2.0 * M_PI / 180.0);  // Only the last pose is off.
  const RelationsResult off = EvaluateRelations(estimate, relations, {});
  EXPECT_NEAR(off.trans_max_m, 0.1, 1e-9);
  EXPECT_NEAR(off.trans_mean_m, 0.1 / 3.0, 1e-9);
  EXPECT_NEAR(off.rot_max_deg, 2.0, 1e-9);
}

TEST(Relations, MissingPosesAreAnErrorUnlessSkipped) {
  const auto truth = Square();
  Relation orphan = Between(truth, 0, 1);
  orphan.t2 = 9.0;
  const std::vector<Relation> relations{Between(truth, 0, 1), orphan};
  EXPECT_THROW(EvaluateRelations(truth, relations, {}), InputError);
  RelationsOptions skip;
  skip.skip_missing = true;
  const RelationsResult r = EvaluateRelations(truth, relations, skip);
  EXPECT_EQ(r.relations, 1);
  EXPECT_EQ(r.missing, 1);
}

TEST(Relations, ReaderNamesLineAndField) {
  TempDir dir;
  WriteText(dir / "r.relations", "1 2 0 0 0 0 0 0\n1 2 0 0 0 0 zero 0\n");
  try {
    ReadRelations(dir / "r.relations");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().field, "pitch");
  }
}

// The published raw-odometry scores (Kümmerle et al.; ../shared/data/README.md):
// ACES about 0.55 m, Intel about 7.4 m. Import and metric together must agree.
TEST(Relations, RawOdometryOfTheRealLogsMatchesThePublishedScores) {
  const std::string shared = SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real-log check skipped";
  TempDir dir;
  const struct {
    const char* log;
    const char* relations;
    double published_m;
  } cases[] = {{"aces.clf.gz", "aces.relations", 0.55}, {"intel.clf.gz", "intel.relations", 7.4}};
  for (const auto& c : cases) {
    const std::string out = dir / c.log;
    mapping::ImportCarmen(shared + "/freiburg/" + c.log, out, mapping::CarmenImportOptions());
    const Dataset dataset = Dataset::Load(out);
    std::vector<TimedPose2> poses;
    for (const OdomSample& s : *dataset.scan_odometry) poses.push_back({s.t, s.odom_from_base});
    const RelationsResult r =
        EvaluateRelations(poses, ReadRelations(shared + "/freiburg/" + c.relations), {});
    EXPECT_EQ(r.missing, 0);
    EXPECT_NEAR(r.trans_mean_m, c.published_m, 0.01 * c.published_m + 0.005) << c.log;
  }
}

}  // namespace
}  // namespace twintag::evaluation
