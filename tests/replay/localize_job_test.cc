// End-to-end localization on simulated recordings: dual-tag start-up,
// tracking accuracy, kidnap detection and recovery, the LiDAR gate against a
// moved tag pair, and the LiDAR-only modes.
#include "twintag/replay/localize_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/sim/simulator.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::replay {
namespace {

namespace fs = std::filesystem;
using evaluation::KidnapOutcome;
using evaluation::ScoringStatus;
using localization::ParseInitMode;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

// An L-shaped room (no symmetry), a tag pair seen from the start, a kidnap to
// the other end of the room and a second pair seen after it.
const char* kKidnapWorld = R"(format: twintag-world
version: 1
name: kidnap
tags: {family: tag36h11, size: 0.16}
walls: [{points: [[0, 0], [10, 0], [10, 6], [5, 6], [5, 9], [0, 9]], closed: true, height: 3}]
boxes:
  - {name: a, center: [4, 3], size: [0.4, 1.6], height: 1.5,
     tags: [{face: back, ids: [1, 2], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: b, center: [8, 4.5], size: [1.0, 0.4], height: 1.5,
     tags: [{face: right, ids: [3, 4], offsets: [-0.3, 0.3], height: 0.6}]}
  - {name: clutter, center: [2, 7], size: [1, 1], height: 1}
  - {name: pillar, center: [7, 1.5], size: [0.3, 0.3], height: 3}
robot:
  drive: diff
  start: [1.5, 3.0, 0.0]
  max_speed: 0.5
  path:
    - {to: [2.5, 3.0], yaw_deg: 0, stop: 2}
    - [2.5, 1.2]
    - [1.2, 1.2]
    - {kidnap_to: [8.5, 1.2, 1.5708], carried: 1}
    - {to: [8.5, 2.4], yaw_deg: 90, stop: 3}
laser: {rate: 12.5}
camera: {rate: 3}
)";

// Named tolerances (the targets of the localizer issue).
constexpr double kFirstFixMaxM = 0.03;
constexpr double kFirstFixMaxDeg = 0.5;
constexpr double kTrackingAteMaxM = 0.02;
constexpr double kRecoveryMaxS = 1.0;
constexpr double kConfidentlyWrongMaxS = 1.0;
// The kidnap world's main run, about 1.5x what it measures (printed): first
// fix 2.8 mm / 0.011 deg, ATE 2.5 mm, lost 0.20 s after the pick-up,
// confidently wrong 0.24 s (the carry before the kidnap shows), tracking with
// an error above 0.2 m the same 0.24 s.
constexpr double kMeasuredFirstFixMaxM = 0.0045;
constexpr double kMeasuredFirstFixMaxDeg = 0.017;
constexpr double kMeasuredAteMaxM = 0.004;
constexpr double kMeasuredLostAfterS = 0.3;
constexpr double kMeasuredConfidentlyWrongMaxS = 0.36;
constexpr double kMeasuredAbove02MaxS = 0.36;

class LocalizeJob : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    WriteText(*dir_ / "kidnap.yaml", kKidnapWorld);
    sim::SimulateOptions options;
    options.world_file = *dir_ / "kidnap.yaml";
    options.out_dir = *dir_ / "dataset";
    options.seed = 3;
    options.progress = false;
    sim::RunSimulation(options);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string DatasetDir() { return *dir_ / "dataset"; }
  LocalizeOptions Options(const std::string& run) const {
    LocalizeOptions o;
    o.dataset_dir = DatasetDir();
    o.map_yaml = DatasetDir() + "/truth/map.yaml";
    o.tagdb_path = DatasetDir() + "/truth/tags.yaml";
    o.out_dir = run_dir_ / run;
    o.progress = false;
    o.threads = 2;
    return o;
  }
  static TempDir* dir_;
  TempDir run_dir_;
};
TempDir* LocalizeJob::dir_ = nullptr;

TEST_F(LocalizeJob, TagStartUpTracksAndRecoversFromAKidnap) {
  const LocalizeSummary s = RunLocalization(Options("run"));
  ASSERT_TRUE(s.score.has_value());
  ASSERT_TRUE(s.counts.first_fix_t.has_value());
  ASSERT_TRUE(s.score->first_fix_error_m.has_value());
  EXPECT_LT(*s.score->first_fix_error_m, kMeasuredFirstFixMaxM);
  EXPECT_LT(*s.score->first_fix_error_deg, kMeasuredFirstFixMaxDeg);
  ASSERT_TRUE(s.score->ate_rmse_outside_kidnaps_m.has_value());
  EXPECT_LT(*s.score->ate_rmse_outside_kidnaps_m, kMeasuredAteMaxM);
  ASSERT_EQ(s.score->kidnaps.size(), 1u);
  const KidnapOutcome& k = s.score->kidnaps[0];
  std::printf(
      "first fix %.1f mm, %.3f deg; ATE outside the kidnap %.1f mm; lost %.2f s after the pick-up, "
      "recovered %.2f s after the next fix; confidently wrong %.2f s, tracking above 0.2 m %.2f s\n",
      1000 * *s.score->first_fix_error_m, *s.score->first_fix_error_deg,
      1000 * *s.score->ate_rmse_outside_kidnaps_m, k.detected_t ? *k.detected_t - k.t_start : -1.0,
      k.recovered_t && k.next_fix_t ? *k.recovered_t - *k.next_fix_t : -1.0, s.score->confidently_wrong_s,
      s.score->tracking_error_above_0_2m_s);
  ASSERT_TRUE(k.detected_t.has_value());
  EXPECT_LT(*k.detected_t - k.t_start, kMeasuredLostAfterS);
  ASSERT_TRUE(k.next_fix_t && k.recovered_t);
  EXPECT_LT(*k.recovered_t - *k.next_fix_t, kRecoveryMaxS);
  EXPECT_LT(s.score->confidently_wrong_s, kMeasuredConfidentlyWrongMaxS);
  EXPECT_LT(s.score->tracking_error_above_0_2m_s, kMeasuredAbove02MaxS);
  EXPECT_GE(s.score->tracking_error_above_0_2m_s, s.score->confidently_wrong_s);
  EXPECT_LE(s.counts.peak_particles, 2000);
  for (const char* f : {"poses.tum", "diagnostics.csv", "tag_fixes.csv", "summary.json"}) {
    EXPECT_TRUE(fs::exists(run_dir_ / (std::string("run/") + f))) << f;
  }
}

TEST_F(LocalizeJob, SameSeedSameRun) {
  RunLocalization(Options("a"));
  LocalizeOptions b = Options("b");
  b.threads = 1;
  RunLocalization(b);
  EXPECT_EQ(twintag::testing::ReadText(run_dir_ / "a/poses.tum"),
            twintag::testing::ReadText(run_dir_ / "b/poses.tum"));
}

// A truth folder written by another tool: the run completes and says that it
// was not scored, and why; the poses are the scored run's.
TEST_F(LocalizeJob, ForeignTruthSkipsTheScoringNotTheRun) {
  const std::string copy = run_dir_ / "foreign";
  fs::copy(DatasetDir(), copy, fs::copy_options::recursive);
  WriteText(copy + "/truth/kidnaps.csv", "start_time,end_time,where\n10.0,12.0,aisle 3\n");
  WriteText(copy + "/truth/tags.yaml", "tags:\n  - {id: 1, x: 3.0}\n");  // Not ours; localize never reads it.
  LocalizeOptions o = Options("foreign-run");
  o.dataset_dir = copy;
  o.tagdb_path = DatasetDir() + "/truth/tags.yaml";
  const LocalizeSummary s = RunLocalization(o);
  EXPECT_EQ(s.scoring, ScoringStatus::kSkipped);
  EXPECT_NE(s.scoring_skipped_reason.find("kidnaps.csv"), std::string::npos) << s.scoring_skipped_reason;
  EXPECT_FALSE(s.score.has_value());
  ASSERT_TRUE(s.counts.first_fix_t.has_value());
  const std::string summary = twintag::testing::ReadText(run_dir_ / "foreign-run/summary.json");
  EXPECT_NE(summary.find("\"skipped\""), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"truth\""), std::string::npos);
  bool warned = false;
  for (const std::string& w : s.warnings) warned |= w.find("kidnaps.csv") != std::string::npos;
  EXPECT_TRUE(warned);
  // Unreadable ground truth likewise; the filter does not depend on truth.
  WriteText(copy + "/truth/kidnaps.csv", "t_start,t_end\n");
  WriteText(copy + "/groundtruth.tum", "# exported by another tool\n0.0 1 2 three\n");
  const LocalizeSummary g = RunLocalization(Options("scored-run"));
  o.out_dir = run_dir_ / "foreign-gt";
  const LocalizeSummary h = RunLocalization(o);
  EXPECT_EQ(h.scoring, ScoringStatus::kSkipped);
  EXPECT_NE(h.scoring_skipped_reason.find("groundtruth.tum"), std::string::npos) << h.scoring_skipped_reason;
  EXPECT_EQ(g.scoring, ScoringStatus::kScored);
  EXPECT_EQ(twintag::testing::ReadText(run_dir_ / "scored-run/poses.tum"),
            twintag::testing::ReadText(run_dir_ / "foreign-gt/poses.tum"));
}

// Tags 1 and 2 moved 1 m along their face after the survey: their fix must
// not place the robot; the filter starts at the other pair instead.
TEST_F(LocalizeJob, LidarGateRejectsAMovedTagPair) {
  tagdb::TagDatabase db = tagdb::ReadTagDatabase(DatasetDir() + "/truth/tags.yaml");
  for (tagdb::TagRecord& t : db.tags) {
    if (t.id == 1 || t.id == 2) t.map_from_tag.translation().y() += 1.0;
  }
  LocalizeOptions o = Options("moved");
  o.tagdb_path = run_dir_ / "moved.yaml";
  tagdb::WriteTagDatabase(o.tagdb_path, db);
  const LocalizeSummary s = RunLocalization(o);
  ASSERT_TRUE(s.score.has_value());
  EXPECT_GT(s.counts.gate_rejections, 0);
  EXPECT_LT(s.score->confidently_wrong_s, kConfidentlyWrongMaxS);
  ASSERT_TRUE(s.counts.first_fix_t.has_value());
  EXPECT_GT(*s.counts.first_fix_t, s.score->kidnaps.at(0).t_start);  // Started from tags 3 and 4.
  EXPECT_LT(*s.score->first_fix_error_m, kFirstFixMaxM);
}

// LiDAR only, started from a given pose: the kidnap is detected as lost.
TEST_F(LocalizeJob, LidarOnlyDetectsTheKidnap) {
  LocalizeOptions o = Options("pose");
  o.tagdb_path.clear();
  o.init = *ParseInitMode("pose:1.5,3.0,0.0");
  const LocalizeSummary s = RunLocalization(o);
  ASSERT_TRUE(s.score.has_value());
  ASSERT_EQ(s.score->kidnaps.size(), 1u);
  ASSERT_TRUE(s.score->kidnaps[0].detected_t.has_value());
  EXPECT_LT(*s.score->kidnaps[0].detected_t - s.score->kidnaps[0].t_start, 1.5);
  EXPECT_GE(s.counts.lost_events, 1);
}

// A copy of the dataset with 5 s of all-NaN scans (a LiDAR outage), one image
// that does not decode, and a tag database that lacks tag 3.
TEST_F(LocalizeJob, SurvivesOutagesAndUnknownTags) {
  const fs::path copy = run_dir_ / "faulty";
  fs::copy(DatasetDir(), copy, fs::copy_options::recursive);
  {
    const std::string scans = twintag::testing::ReadText((copy / "scans.csv").string());
    std::string out;
    size_t start = 0;
    bool header = true;
    while (start < scans.size()) {
      const size_t end = scans.find('\n', start);
      std::string line = scans.substr(start, end - start);
      start = end == std::string::npos ? scans.size() : end + 1;
      if (!header) {
        const double t = std::stod(line.substr(0, line.find(',')));
        if (t >= 4.0 && t < 9.0) {
          const size_t commas = static_cast<size_t>(std::count(line.begin(), line.end(), ','));
          line = line.substr(0, line.find(','));
          for (size_t i = 0; i < commas; ++i) line += ",nan";
        }
      }
      header = false;
      out += line + "\n";
    }
    WriteText((copy / "scans.csv").string(), out);
  }
  const twintag::Dataset dataset = twintag::Dataset::Load(copy.string());
  WriteText(dataset.PathOf(dataset.images.at(3).file), "not a png");
  tagdb::TagDatabase db = tagdb::ReadTagDatabase(DatasetDir() + "/truth/tags.yaml");
  db.tags.erase(
      std::remove_if(db.tags.begin(), db.tags.end(), [](const tagdb::TagRecord& t) { return t.id == 3; }),
      db.tags.end());
  db.pairs.clear();
  LocalizeOptions o = Options("faulty-run");
  o.dataset_dir = copy.string();
  o.tagdb_path = run_dir_ / "no3.yaml";
  tagdb::WriteTagDatabase(o.tagdb_path, db);
  const LocalizeSummary s = RunLocalization(o);
  ASSERT_TRUE(s.score.has_value());
  EXPECT_EQ(s.counts.images_unreadable, 1);
  EXPECT_GT(s.counts.unknown_tag_sightings, 0);
  bool named_image = false, named_tag = false;
  for (const std::string& w : s.warnings) {
    named_image = named_image || w.find(dataset.images.at(3).file) != std::string::npos;
    named_tag = named_tag || w.find("tag 3 is not in the tag database") != std::string::npos;
  }
  EXPECT_TRUE(named_image);
  EXPECT_TRUE(named_tag);
  EXPECT_LT(s.score->confidently_wrong_s, kConfidentlyWrongMaxS);
  ASSERT_TRUE(s.score->ate_rmse_outside_kidnaps_m.has_value());
  EXPECT_LT(*s.score->ate_rmse_outside_kidnaps_m, 0.05);  // Odometry alone through the outage.
}

TEST_F(LocalizeJob, BadInputsAreNamed) {
  LocalizeOptions o = Options("bad");
  o.tagdb_path.clear();
  EXPECT_THROW(RunLocalization(o), InputError);  // --init tags without a tag database.
  o = Options("bad2");
  o.map_yaml = run_dir_ / "missing.yaml";
  EXPECT_THROW(RunLocalization(o), InputError);
  EXPECT_FALSE(fs::exists(run_dir_ / "bad2"));
  tagdb::TagDatabase db = tagdb::ReadTagDatabase(DatasetDir() + "/truth/tags.yaml");
  db.family = "tag25h9";
  o = Options("bad3");
  o.tagdb_path = run_dir_ / "family.yaml";
  tagdb::WriteTagDatabase(o.tagdb_path, db);
  try {
    RunLocalization(o);
    ADD_FAILURE() << "accepted a tag25h9 database";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("family"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(run_dir_ / "bad3"));
  EXPECT_FALSE(ParseInitMode("pose:1,2").has_value());
  EXPECT_FALSE(ParseInitMode("pose:1,2,x").has_value());
  EXPECT_FALSE(ParseInitMode("everywhere").has_value());
}

}  // namespace
}  // namespace twintag::replay
