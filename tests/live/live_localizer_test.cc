// The live node's logic without ROS: start-up policy, commands, pose file,
// state and reason, refused scans. Driven in the tiny room
// (tests/testing/fixtures.h); each test well under a second.
#include "twintag/live/live_localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "testing/fixtures.h"
#include "testing/temp_dir.h"
#include "twintag/localization/likelihood_field.h"

namespace twintag::live {
namespace {

using localization::AmclParams;
using localization::DistanceField;
using localization::RobotModelType;
using localization::TagFixOptions;
using twintag::testing::PoseNear;

constexpr double kScanPeriodS = 0.08;

// About 1.5x what these runs measure (printed).
constexpr double kSelfStartToleranceM = 0.0055;  // Measured 3.6 mm (fix, one scan later).
constexpr double kFixToleranceRad = 0.0015;
constexpr double kPoseToleranceM = 0.02;  // A user's pose, refined on the scans.
constexpr double kPoseToleranceRad = 0.01;
constexpr uint64_t kSeed = 5;

const Pose2 kStart(1.5, 2.6, 0.0);  // Tags 1 and 2 1.5 m ahead.

localization::LocalizerSetup RoomSetup(const mapping::OccupancyGrid& grid, const DistanceField& field,
                                       const tagdb::TagDatabase* tags) {
  localization::LocalizerSetup setup;
  setup.grid = &grid;
  setup.field = &field;
  setup.database = tags;
  setup.seed = kSeed;
  return setup;
}

// A robot in the tiny room feeding a LiveLocalizer as the node does: the
// odometry at each scan, and tag observations a little after their image.
class LiveRobot {
 public:
  explicit LiveRobot(LiveOptions options = {}, bool with_tags = true)
      : grid_(twintag::testing::TinyRoom()),
        field_(DistanceField::Build(grid_, AmclParams().sensor.laser_likelihood_max_dist)),
        laser_(twintag::testing::TinyLaser()),
        tags_(twintag::testing::TinyRoomTags()),
        live_(RoomSetup(grid_, field_, with_tags ? &tags_ : nullptr), options),
        rng_(kSeed) {}

  LiveScanOutput Step(const Pose2& truth, bool camera = true) {
    t_ += kScanPeriodS;
    odom_ = odom_from_map_ * truth;
    live_.AddOdometry(t_, odom_);
    LiveScanOutput out =
        live_.AddScan(t_, laser_, twintag::testing::SynthesizeScan(grid_, laser_, truth, t_, 0.01, &rng_));
    // The previous image is detected by now (it took a scan period).
    last_tags_.reset();
    if (pending_view_) last_tags_ = live_.AddTags(pending_view_->first, pending_view_->second);
    pending_view_.reset();
    if (camera) {
      auto view = twintag::testing::SynthesizeTagView(tags_, truth, {}, &rng_);
      if (!view.empty()) pending_view_ = {t_, std::move(view)};
    }
    return out;
  }
  void Teleport(const Pose2& truth) { odom_from_map_ = odom_ * truth.inverse(); }

  LiveLocalizer& live() { return live_; }
  const mapping::OccupancyGrid& grid() const { return grid_; }
  const LaserSpec& laser() const { return laser_; }
  const std::optional<LiveTagOutput>& last_tags() const { return last_tags_; }
  double t() const { return t_; }
  const Pose2& odom() const { return odom_; }

 private:
  mapping::OccupancyGrid grid_;
  DistanceField field_;
  LaserSpec laser_;
  tagdb::TagDatabase tags_;
  LiveLocalizer live_;
  std::mt19937_64 rng_;
  Pose2 odom_from_map_{-1.0, 0.5, 0.3};
  Pose2 odom_;
  double t_ = 50.0;
  std::optional<std::pair<double, std::vector<localization::TagObservation>>> pending_view_;
  std::optional<LiveTagOutput> last_tags_;
};

double ErrorM(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST(LiveLocalizer, StartsItselfFromTheFirstTagPairAndGivesMapFromOdom) {
  LiveRobot robot;
  const LiveScanOutput first = robot.Step(kStart);
  EXPECT_TRUE(first.accepted);
  EXPECT_FALSE(first.has_pose);
  EXPECT_EQ(first.status.reason, StateReason::kWaitingForTags);
  robot.Step(kStart);  // The first image's tags arrive after this scan.
  ASSERT_TRUE(robot.last_tags().has_value());
  EXPECT_TRUE(robot.last_tags()->accepted);
  EXPECT_EQ(robot.last_tags()->status.reason, StateReason::kTrackingFromTags);
  const LiveScanOutput out = robot.Step(kStart);
  ASSERT_TRUE(out.has_pose);
  EXPECT_EQ(out.status.state, LocalizerState::kTracking);
  EXPECT_GT(out.status.score, 0.9);
  EXPECT_TRUE(PoseNear(out.output.map_from_base, kStart, kSelfStartToleranceM, kFixToleranceRad));
  // What a node publishes, composed with the odometry, is the pose.
  EXPECT_TRUE(PoseNear(out.map_from_odom * out.odom_from_base, out.output.map_from_base, 1e-9, 1e-9));
  std::printf("self-start: %.1f mm off, score %.2f\n", 1000 * ErrorM(out.output.map_from_base, kStart),
              out.status.score);
  EXPECT_EQ(robot.live().counters().fixes_accepted, 2);  // The start, then a confirmation.
}

TEST(LiveLocalizer, AnInitialPoseIsCarriedFromItsStampByOdometry) {
  LiveRobot robot(LiveOptions(), /*with_tags=*/false);
  EXPECT_EQ(robot.Step(kStart, false).status.reason, StateReason::kWaitingForPose);
  const double given_at = robot.t();
  robot.Step(Pose2(kStart.x + 0.1, kStart.y, 0.0), false);
  // A user clicked the pose of the previous scan's time; it arrives late.
  robot.live().SetInitialPose(given_at, Pose2(kStart.x + 0.05, kStart.y - 0.04, 0.02),
                              Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  LiveScanOutput out;
  Pose2 truth = kStart;
  for (int k = 0; k < 15; ++k) {
    truth = Pose2(kStart.x + 0.1 + 0.03 * k, kStart.y, 0.0);
    out = robot.Step(truth, false);
  }
  EXPECT_EQ(out.status.reason, StateReason::kTrackingFromPose);
  EXPECT_TRUE(PoseNear(out.output.map_from_base, truth, kPoseToleranceM, kPoseToleranceRad));
  std::printf("from initialpose: %.1f mm off after 15 scans\n",
              1000 * ErrorM(out.output.map_from_base, truth));
}

TEST(LiveLocalizer, AnUnusableInitialPoseIsRefusedAndABadCovarianceReplaced) {
  LiveRobot robot(LiveOptions(), /*with_tags=*/false);
  robot.Step(kStart, false);
  EXPECT_NE(robot.live().SetInitialPose(robot.t(), Pose2(NAN, 0.0, 0.0), Eigen::Matrix3d::Identity()), "");
  EXPECT_EQ(robot.live().status().state, LocalizerState::kUninitialized);
  Eigen::Matrix3d negative = -Eigen::Matrix3d::Identity();
  EXPECT_NE(robot.live().SetInitialPose(robot.t(), kStart, negative).find("initial_cov"), std::string::npos);
  const LiveScanOutput out = robot.Step(kStart, false);
  ASSERT_TRUE(out.has_pose);
  EXPECT_TRUE(out.output.map_from_base.x == out.output.map_from_base.x);  // Not NaN.
  EXPECT_TRUE(PoseNear(out.output.map_from_base, kStart, kPoseToleranceM, kPoseToleranceRad));
}

TEST(LiveLocalizer, GlobalLocalizationTriesARecentTagPairFirst) {
  LiveRobot robot;
  robot.Step(kStart);
  robot.Step(kStart);
  robot.Step(kStart);
  robot.live().GlobalLocalization();
  const LiveStatus status = robot.live().status();
  EXPECT_EQ(status.state, LocalizerState::kTracking);
  EXPECT_EQ(status.reason, StateReason::kTrackingFromTags);
  EXPECT_LE(status.particles, AmclParams().tags.tag_init_particles);
}

TEST(LiveLocalizer, GlobalLocalizationWithoutTagsInViewFallsBackToAUniformCloud) {
  LiveOptions options;
  options.global_tag_wait_s = 0.5;
  LiveRobot robot(options);
  robot.Step(kStart);
  robot.Step(kStart);
  const Pose2 elsewhere(6.0, 4.0, 1.0);  // No tag in view there.
  robot.Teleport(elsewhere);
  robot.Step(elsewhere, false);
  // The last tag pair is recent but its fix does not fit this scan.
  robot.live().GlobalLocalization();
  EXPECT_EQ(robot.live().status().reason, StateReason::kGlobalWaitingForTags);
  int scans = 0;
  while (robot.live().status().reason == StateReason::kGlobalWaitingForTags && scans < 20) {
    robot.Step(elsewhere);
    ++scans;
  }
  EXPECT_NEAR(scans * kScanPeriodS, options.global_tag_wait_s, 1.5 * kScanPeriodS);
  EXPECT_EQ(robot.live().status().particles, AmclParams().filter.max_particles);
  EXPECT_EQ(robot.live().status().reason, StateReason::kGlobalConverging);
}

TEST(LiveLocalizer, APoseFileRestartsWhereTheRobotStoodIfTheScanAgrees) {
  twintag::testing::TempDir dir;
  LiveOptions options;
  options.pose_file = dir / "pose.yaml";
  const Pose2 parked(2.0, 3.0, 0.3);
  {
    LiveRobot robot(options);
    EXPECT_EQ(robot.live().pose_file_outcome(), PoseFileOutcome::kAbsent);
    robot.Step(kStart);
    for (int k = 1; k <= 20; ++k) robot.Step(Pose2(kStart.x + 0.025 * k, kStart.y + 0.02 * k, 0.015 * k));
    for (int k = 0; k < 40; ++k) robot.Step(parked, false);  // Parked past the save period.
    EXPECT_GE(robot.live().counters().pose_file_writes, 2);
    EXPECT_TRUE(robot.live().SavePose());  // At shutdown, where it stands.
    ASSERT_TRUE(std::filesystem::exists(options.pose_file));
  }
  {  // Switched on where it stood: tracking from the first scan, no tags needed.
    LiveRobot robot(options);
    const LiveScanOutput out = robot.Step(parked, false);
    EXPECT_EQ(robot.live().pose_file_outcome(), PoseFileOutcome::kUsed) << robot.live().pose_file_message();
    EXPECT_EQ(out.status.reason, StateReason::kTrackingFromPoseFile);
    ASSERT_TRUE(out.has_pose);
    EXPECT_TRUE(PoseNear(out.output.map_from_base, parked, kPoseToleranceM, kPoseToleranceRad));
  }
  {  // Pushed elsewhere while off: the scan disagrees, wait for the tags.
    LiveRobot robot(options);
    const LiveScanOutput out = robot.Step(Pose2(7.5, 1.5, 2.0), false);
    EXPECT_EQ(robot.live().pose_file_outcome(), PoseFileOutcome::kRejectedByScan);
    EXPECT_EQ(out.status.reason, StateReason::kWaitingForTags);
    EXPECT_FALSE(out.has_pose);
  }
}

TEST(LiveLocalizer, ABrokenPoseFileIsReportedNotFatal) {
  twintag::testing::TempDir dir;
  LiveOptions options;
  options.pose_file = dir / "pose.yaml";
  std::ofstream(options.pose_file) << "format: twintag-pose 1\nt: 1\nx: [oops\n";
  LiveRobot robot(options);
  robot.Step(kStart, false);
  EXPECT_FALSE(robot.live().SavePose());  // Not tracking: nothing to keep.
  EXPECT_EQ(robot.live().pose_file_outcome(), PoseFileOutcome::kUnreadable);
  EXPECT_NE(robot.live().pose_file_message().find("pose.yaml"), std::string::npos)
      << robot.live().pose_file_message();
  EXPECT_EQ(robot.live().status().reason, StateReason::kWaitingForTags);
}

TEST(LiveLocalizer, APoseFileOfAnotherMapIsNotUsed) {
  twintag::testing::TempDir dir;
  LiveOptions options;
  options.pose_file = dir / "pose.yaml";
  SavedPose saved;
  saved.map_from_base = kStart;
  saved.map = {100, 100, 0.05, Pose2()};
  WritePoseFile(options.pose_file, saved);
  LiveRobot robot(options);
  robot.Step(kStart, false);
  EXPECT_EQ(robot.live().pose_file_outcome(), PoseFileOutcome::kOtherMap);
}

TEST(LiveLocalizer, AKidnapSaysLostAndWhyThenTheTagsRecover) {
  LiveRobot robot;
  for (int k = 0; k < 5; ++k) robot.Step(kStart);
  const Pose2 put_down(8.0, 2.2, 0.0);  // East wall tags 3, 4 ahead.
  robot.Teleport(put_down);
  LiveScanOutput out = robot.Step(put_down, false);
  EXPECT_EQ(out.status.state, LocalizerState::kDoubtful);  // At once: the scan does not fit.
  EXPECT_EQ(out.status.reason, StateReason::kDoubtfulScanFit);
  EXPECT_TRUE(out.has_pose);
  for (int k = 0; k < 12 && out.status.state != LocalizerState::kLost; ++k) out = robot.Step(put_down, false);
  EXPECT_EQ(out.status.state, LocalizerState::kLost);
  EXPECT_EQ(out.status.reason, StateReason::kLostScanFit);
  EXPECT_LT(out.status.score, AmclParams().recovery.lost_fit);
  EXPECT_EQ(robot.live().counters().lost_events, 1);
  robot.Step(put_down);
  out = robot.Step(put_down);
  ASSERT_TRUE(robot.last_tags().has_value());
  EXPECT_EQ(robot.last_tags()->output.sighting.decision, localization::TagDecision::kInitialized)
      << localization::TagDecisionName(robot.last_tags()->output.sighting.decision) << " "
      << robot.last_tags()->output.sighting.fix.reason;
  out = robot.Step(put_down);
  EXPECT_EQ(out.status.reason, StateReason::kTrackingFromTags);
  EXPECT_LT(ErrorM(out.output.map_from_base, put_down), 0.03);
}

TEST(LiveLocalizer, AScanOnAnotherBeamGridIsRefusedAndCounted) {
  LiveRobot robot;
  robot.Step(kStart);
  LaserSpec other = robot.laser();
  other.beams = 90;
  other.angle_increment_rad *= 2;
  Scan scan;
  scan.ranges_m.assign(90, 3.0f);
  robot.live().AddOdometry(robot.t() + 0.01, robot.odom());
  const LiveScanOutput refused = robot.live().AddScan(robot.t() + 0.01, other, scan);
  EXPECT_FALSE(refused.accepted);
  EXPECT_NE(refused.refusal.find("beam grid changed"), std::string::npos) << refused.refusal;
  scan.ranges_m.assign(10, 3.0f);  // Fewer ranges than its own beam count.
  EXPECT_FALSE(robot.live().AddScan(robot.t() + 0.02, robot.laser(), scan).accepted);
  EXPECT_EQ(robot.live().counters().scans_refused, 2);
  EXPECT_TRUE(robot.Step(kStart).accepted);  // And it goes on.
}

TEST(LiveLocalizer, UnknownTagIdsAreCounted) {
  LiveRobot robot;
  robot.Step(kStart, false);
  auto view = twintag::testing::SynthesizeTagView(twintag::testing::TinyRoomTags(), kStart);
  ASSERT_EQ(view.size(), 2u);
  view[0].id = 99;
  view[1].id = 98;
  const LiveTagOutput out = robot.live().AddTags(robot.t(), view);
  EXPECT_FALSE(out.accepted);
  EXPECT_EQ(robot.live().counters().unknown_tag_sightings, 2);
  EXPECT_EQ(robot.live().counters().fixes_not_ok, 1);
}

TEST(LiveLocalizer, BadOptionsAreRefusedByName) {
  LiveOptions options;
  options.pose_file_period_s = 0.0;
  EXPECT_NE(options.Check().find("pose_file_period_s"), std::string::npos);
  const mapping::OccupancyGrid grid = twintag::testing::TinyRoom();
  const DistanceField field = DistanceField::Build(grid, 2.0);
  localization::LocalizerSetup setup = RoomSetup(grid, field, nullptr);
  setup.params.filter.min_particles = 0;
  try {
    LiveLocalizer live(setup, LiveOptions());
    ADD_FAILURE() << "took min_particles 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_particles"), std::string::npos) << e.what();
  }
  setup = RoomSetup(grid, field, nullptr);
  setup.field = nullptr;
  EXPECT_THROW(LiveLocalizer(setup, LiveOptions()), std::invalid_argument);
}

TEST(PoseFile, RoundTripsAndNamesABadField) {
  twintag::testing::TempDir dir;
  const std::string path = dir / "p.yaml";
  SavedPose pose;
  pose.t = 12.5;
  pose.map_from_base = Pose2(1.25, -3.5, 0.7);
  pose.covariance = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
  pose.map = {200, 100, 0.05, Pose2(-5, -2.5, 0)};
  WritePoseFile(path, pose);
  const SavedPose back = ReadPoseFile(path);
  EXPECT_TRUE(PoseNear(back.map_from_base, pose.map_from_base, 1e-9, 1e-9));
  EXPECT_TRUE(back.covariance.isApprox(pose.covariance, 1e-9));
  EXPECT_TRUE(back.map.Matches(pose.map));
  std::ofstream(path) << "format: twintag-pose 1\nt: 1\nx: 1\ny: 2\nyaw: 0\ncovariance: [1, 2]\nmap: {}\n";
  try {
    ReadPoseFile(path);
    FAIL() << "accepted a 2-number covariance";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("covariance"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "format: twintag-pose 1\nspeed: 3\n";
  EXPECT_THROW(ReadPoseFile(path), InputError);
}

}  // namespace
}  // namespace twintag::live
