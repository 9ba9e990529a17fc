#include "twintag/replay/run_folder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::replay {
namespace {

namespace fs = std::filesystem;
using localization::InitSource;
using localization::LocalizerState;
using localization::TagDecision;
using localization::TagFixMethod;
using localization::TagFixStatus;
using twintag::testing::ReadText;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

// Written with 5-6 decimals.
constexpr double kWrittenTolerance = 1e-5;

// A run folder with one row of each kind, written by the writers.
void WriteSmallRun(const std::string& dir) {
  fs::create_directories(dir);
  WriteTum(dir + "/" + kPosesFile, std::vector<TimedPose2>{{1.0, Pose2(1.0, 2.0, 0.5)}});
  WriteDiagnostics(
      dir + "/" + kDiagnosticsFile,
      {{0.5, 0, 0, 0, 0, LocalizerState::kUninitialized, InitSource::kNone},
       {1.0, 300, 0.01, 0.02, 0.003, LocalizerState::kTracking, InitSource::kTags, 0.4, 0.002, true}});
  WriteFixes(dir + "/" + kFixesFile, {{0.9,
                                       TagFixMethod::kDual,
                                       TagFixStatus::kOk,
                                       TagDecision::kInitialized,
                                       Pose2(1.0, 2.0, 0.5),
                                       {3, 7},
                                       0.97,
                                       ""},
                                      {1.5,
                                       TagFixMethod::kMulti,
                                       TagFixStatus::kRejected,
                                       TagDecision::kNoFix,
                                       Pose2(),
                                       {1, 2, 3},
                                       0.0,
                                       "residual 3 px, too high"}});
  RunSummary summary;
  summary.dataset_dir = "data/x";
  summary.init = localization::InitMode::Kind::kGlobal;
  summary.seed = 7;
  summary.counts.scans = 2;
  summary.counts.first_fix_t = 0.9;
  summary.scoring = evaluation::ScoringStatus::kScored;
  evaluation::RunScore score;
  score.ate_rmse_m = 0.012;
  score.tracking_s = 3.5;
  score.tracking_error_above_0_2m_s = 0.25;
  score.degraded_s = 1.5;
  score.max_error_not_degraded_m = 0.03;
  score.position_nees_major = 0.8;
  score.kidnaps.push_back({2.0, 3.0, 2.4, std::nullopt, 3.7});
  summary.score = score;
  summary.warnings = {"a warning"};
  WriteRunSummary(dir + "/" + kSummaryFile, summary);
}

TEST(RunFolder, ReadsBackWhatItsWritersWrote) {
  TempDir tmp;
  const std::string dir = tmp / "run";
  WriteSmallRun(dir);
  const RunFolder run = ReadRunFolder(dir);
  ASSERT_EQ(run.poses.size(), 1u);
  EXPECT_NEAR(run.poses[0].pose.yaw, 0.5, kWrittenTolerance);
  ASSERT_EQ(run.diagnostics.size(), 2u);
  EXPECT_EQ(run.diagnostics[1].state, LocalizerState::kTracking);
  EXPECT_EQ(run.diagnostics[1].init_source, InitSource::kTags);
  EXPECT_EQ(run.diagnostics[1].particles, 300);
  EXPECT_NEAR(run.diagnostics[1].var_yaw, 0.003, kWrittenTolerance);
  EXPECT_NEAR(run.diagnostics[1].sigma_major, 0.4, kWrittenTolerance);
  EXPECT_NEAR(run.diagnostics[1].sigma_minor, 0.002, kWrittenTolerance);
  EXPECT_TRUE(run.diagnostics[1].degraded);
  EXPECT_FALSE(run.diagnostics[0].degraded);
  ASSERT_EQ(run.fixes.size(), 2u);
  EXPECT_EQ(run.fixes[0].method, TagFixMethod::kDual);
  EXPECT_EQ(run.fixes[0].decision, TagDecision::kInitialized);
  EXPECT_EQ(run.fixes[0].tags, (std::vector<int>{3, 7}));
  EXPECT_NEAR(run.fixes[0].fit, 0.97, kWrittenTolerance);
  EXPECT_EQ(run.fixes[1].status, TagFixStatus::kRejected);
  EXPECT_EQ(run.fixes[1].reason, "residual 3 px; too high");  // A CSV field holds no comma.
  const RunSummary& s = run.summary;
  EXPECT_EQ(s.dataset_dir, "data/x");
  EXPECT_EQ(s.init, localization::InitMode::Kind::kGlobal);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.counts.scans, 2);
  EXPECT_EQ(s.scoring, evaluation::ScoringStatus::kScored);
  ASSERT_TRUE(s.score);
  EXPECT_DOUBLE_EQ(*s.score->ate_rmse_m, 0.012);
  EXPECT_DOUBLE_EQ(s.score->tracking_error_above_0_2m_s, 0.25);
  EXPECT_DOUBLE_EQ(s.score->degraded_s, 1.5);
  EXPECT_DOUBLE_EQ(*s.score->max_error_not_degraded_m, 0.03);
  EXPECT_DOUBLE_EQ(*s.score->position_nees_major, 0.8);
  EXPECT_FALSE(s.score->position_nees_minor);
  ASSERT_EQ(s.score->kidnaps.size(), 1u);
  EXPECT_DOUBLE_EQ(*s.score->kidnaps[0].detected_t, 2.4);
  EXPECT_FALSE(s.score->kidnaps[0].next_fix_t);
  EXPECT_EQ(s.warnings, std::vector<std::string>{"a warning"});
  EXPECT_NE(ReadText(dir + "/" + kSummaryFile).find("\"kidnaps_detected\": 1"), std::string::npos);
}

TEST(RunFolder, RefusesADegradedFlagThatIsNotZeroOrOne) {
  TempDir tmp;
  const std::string dir = tmp / "run";
  WriteSmallRun(dir);
  WriteText(dir + "/" + kDiagnosticsFile,
            "t,particles,var_x,var_y,var_yaw,state,init_source,sigma_major,sigma_minor,degraded\n"
            "1.0,10,0,0,0,tracking,tags,0.1,0.01,0\n1.1,10,0,0,0,tracking,tags,0.1,0.01,yes\n");
  try {
    ReadRunFolder(dir);
    FAIL() << "a degraded flag 'yes' was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("diagnostics.csv"), std::string::npos) << what;
    EXPECT_NE(what.find(":3"), std::string::npos) << what;
  }
}

TEST(RunFolder, NamesTheFileAndLineOfAnUnknownState) {
  TempDir tmp;
  const std::string dir = tmp / "run";
  WriteSmallRun(dir);
  WriteText(dir + "/" + kDiagnosticsFile,
            "t,particles,var_x,var_y,var_yaw,state,init_source,sigma_major,sigma_minor,degraded\n"
            "1.0,10,0,0,0,dozing,none,0,0,0\n");
  try {
    ReadRunFolder(dir);
    FAIL() << "an unknown state was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("diagnostics.csv"), std::string::npos) << what;
    EXPECT_NE(what.find(":2"), std::string::npos) << what;
    EXPECT_NE(what.find("dozing"), std::string::npos) << what;
  }
}

TEST(RunFolder, RefusesAnUnknownInitModeInTheSummary) {
  TempDir tmp;
  const std::string dir = tmp / "run";
  WriteSmallRun(dir);
  std::string json = ReadText(dir + "/" + kSummaryFile);
  json.replace(json.find("\"global\""), 8, "\"psychic\"");
  WriteText(dir + "/" + kSummaryFile, json);
  EXPECT_THROW(ReadRunFolder(dir), InputError);
}

}  // namespace
}  // namespace twintag::replay
