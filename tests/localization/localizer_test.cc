// The localizer's state machine driven directly through its streaming API, in
// a tiny room (tests/testing/fixtures.h): no simulated recording, each test
// well under a second.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "testing/fixtures.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/streaming_localizer.h"

namespace twintag::localization {
namespace {

using twintag::testing::PoseNear;

constexpr double kScanPeriodS = 0.08;   // 12.5 Hz.
constexpr double kImageOffsetS = 0.03;  // Images between scans, at their own time.
// Bounds about 1.5x what these runs measure (printed), so a regression fails.
constexpr double kFixToleranceM =
    0.0035;  // Measured 2.1 mm: a 1.5 m dual fix with 4 mm tag noise, LiDAR-polished.
constexpr double kFixToleranceRad = 0.0015;      // Measured 0.05 deg.
constexpr double kRelocalizeToleranceM = 0.028;  // Measured 19.0 mm: the 2 m pair on the east wall.
constexpr double kRelocalizeToleranceRad = 0.01;
constexpr double kTrackToleranceM = 0.03;     // Measured worst 20.5 mm over the path.
constexpr double kTrackToleranceRad = 0.011;  // Measured worst 0.43 deg.
constexpr double kLostWithinS = 0.6;          // Measured 0.40 s (lost_fit_scans = 5 scans at 12.5 Hz).
constexpr uint64_t kSeed = 11;

// A robot in the tiny room: the true pose drives the scans and tag views;
// perfect odometry in a frame of its own (odom != map).
class RoomRobot {
 public:
  explicit RoomRobot(tagdb::TagDatabase database = twintag::testing::TinyRoomTags(),
                     const AmclParams& params = AmclParams())
      : grid_(twintag::testing::TinyRoom()),
        field_(DistanceField::Build(grid_, AmclParams().sensor.laser_likelihood_max_dist)),
        laser_(twintag::testing::TinyLaser()),
        true_tags_(twintag::testing::TinyRoomTags()),
        database_(std::move(database)),
        localizer_([&] {
          LocalizerSetup setup;
          setup.grid = &grid_;
          setup.field = &field_;
          setup.database = &database_;
          setup.laser = laser_;
          setup.params = params;
          setup.seed = kSeed;
          return setup;
        }()),
        rng_(kSeed) {}

  // One scan period at `truth`: odometry, the scan, and (optionally) an image.
  ScanOutput Step(const Pose2& truth, bool camera = true, bool lidar = true) {
    t_ += kScanPeriodS;
    if (!carried_) odom_ = odom_from_map_ * truth;
    localizer_.AddOdometry(t_, odom_);
    Scan scan = twintag::testing::SynthesizeScan(grid_, laser_, truth, t_, 0.01, &rng_);
    if (!lidar)
      std::fill(scan.ranges_m.begin(), scan.ranges_m.end(), std::numeric_limits<float>::quiet_NaN());
    const ScanOutput out = localizer_.AddScan(t_, scan);
    last_tags_.reset();
    if (camera) {
      localizer_.AddOdometry(t_ + kImageOffsetS, odom_);
      const auto view = twintag::testing::SynthesizeTagView(true_tags_, truth, {}, &rng_);
      if (!view.empty()) last_tags_ = localizer_.AddTags(t_ + kImageOffsetS, view);
    }
    return out;
  }
  // Picked up and put down elsewhere: the wheels do not turn.
  void Carry() { carried_ = true; }
  void PutDown(const Pose2& truth) {
    carried_ = false;
    odom_from_map_ = odom_ * truth.inverse();
  }

  const std::optional<TagOutput>& last_tags() const { return last_tags_; }
  StreamingLocalizer& localizer() { return localizer_; }
  double t() const { return t_; }

 private:
  mapping::OccupancyGrid grid_;
  DistanceField field_;
  LaserSpec laser_;
  tagdb::TagDatabase true_tags_, database_;
  StreamingLocalizer localizer_;
  std::mt19937_64 rng_;
  Pose2 odom_from_map_{-1.0, 0.5, 0.3};
  Pose2 odom_;
  bool carried_ = false;
  double t_ = 100.0;
  std::optional<TagOutput> last_tags_;
};

const Pose2 kStart(1.5, 2.6, 0.0);  // Tags 1 and 2 1.5 m ahead.

TEST(Localizer, StartsFromATagPairAtTheImagesTime) {
  RoomRobot robot;
  ScanOutput first = robot.Step(kStart, /*camera=*/false);
  EXPECT_EQ(first.state, LocalizerState::kUninitialized);
  EXPECT_FALSE(first.has_pose);
  robot.Step(kStart);
  ASSERT_TRUE(robot.last_tags().has_value());
  const TagOutput& fix = *robot.last_tags();
  EXPECT_EQ(fix.sighting.decision, TagDecision::kInitialized);
  EXPECT_NE(std::find(fix.events.begin(), fix.events.end(), LocalizerEvent::kInitialized), fix.events.end());
  EXPECT_EQ(fix.state, LocalizerState::kTracking);
  EXPECT_EQ(fix.init_source, InitSource::kTags);
  EXPECT_TRUE(PoseNear(fix.map_from_base, kStart, kFixToleranceM, kFixToleranceRad));
  EXPECT_GT(fix.covariance(0, 0), 0.0);
  std::printf("first fix: %.1f mm, %.2f deg off\n",
              1000 * std::hypot(fix.map_from_base.x - kStart.x, fix.map_from_base.y - kStart.y),
              std::abs(fix.map_from_base.yaw - kStart.yaw) * 180 / M_PI);
}

TEST(Localizer, TracksAlongAPathAndTheTagsConfirmIt) {
  RoomRobot robot;
  robot.Step(kStart);
  int confirmed = 0;
  double worst_m = 0.0, worst_rad = 0.0;
  Pose2 truth = kStart;
  for (int k = 0; k < 60; ++k) {  // 1.2 m forward, then turn left on the spot.
    truth = k < 30 ? Pose2(kStart.x + 0.04 * k, kStart.y, 0.0)
                   : Pose2(kStart.x + 1.16, kStart.y, 0.05 * (k - 29));
    const ScanOutput out = robot.Step(truth);
    ASSERT_EQ(out.state, LocalizerState::kTracking) << "scan " << k;
    ASSERT_TRUE(PoseNear(out.map_from_base, truth, kTrackToleranceM, kTrackToleranceRad)) << "scan " << k;
    if (robot.last_tags() && robot.last_tags()->sighting.decision == TagDecision::kConfirmed) ++confirmed;
    worst_m = std::max(worst_m, std::hypot(out.map_from_base.x - truth.x, out.map_from_base.y - truth.y));
    worst_rad = std::max(worst_rad, std::abs(NormalizeAngle(out.map_from_base.yaw - truth.yaw)));
  }
  std::printf("tracking: worst %.1f mm, %.2f deg; %d fixes confirmed\n", 1000 * worst_m,
              worst_rad * 180 / M_PI, confirmed);
  EXPECT_GT(confirmed, 10);
}

TEST(Localizer, AKidnapIsDetectedAndTheNextTagPairRelocalizes) {
  RoomRobot robot;
  robot.Step(kStart);
  for (int k = 0; k < 10; ++k) robot.Step(kStart);
  robot.Carry();
  const Pose2 put_down(8.0, 2.2, 0.0);  // East wall tags 3, 4 ahead, 2 m.
  robot.PutDown(put_down);
  double lost_at = -1.0;
  const double kidnapped_at = robot.t();
  for (int k = 0; k < 25 && lost_at < 0.0; ++k) {
    const ScanOutput out = robot.Step(put_down, /*camera=*/false);
    if (std::find(out.events.begin(), out.events.end(), LocalizerEvent::kBecameLost) != out.events.end()) {
      lost_at = out.t;
      EXPECT_EQ(out.state, LocalizerState::kLost);
    } else {
      // Doubted from the first scan that does not fit, lost only if it lasts.
      EXPECT_EQ(out.state, LocalizerState::kDoubtful) << "scan " << k;
      EXPECT_EQ(robot.localizer().localizer().doubt_reason(), DoubtReason::kScanFit);
      EXPECT_EQ(std::count(out.events.begin(), out.events.end(), LocalizerEvent::kBecameDoubtful),
                k == 0 ? 1 : 0)
          << "scan " << k;
    }
  }
  ASSERT_GT(lost_at, 0.0) << "never detected lost";
  std::printf("lost %.2f s after the put-down\n", lost_at - kidnapped_at);
  EXPECT_LT(lost_at - kidnapped_at, kLostWithinS);
  robot.Step(put_down);
  ASSERT_TRUE(robot.last_tags().has_value());
  const TagOutput& fix = *robot.last_tags();
  EXPECT_EQ(fix.sighting.decision, TagDecision::kInitialized);
  EXPECT_NE(std::find(fix.events.begin(), fix.events.end(), LocalizerEvent::kRelocalized), fix.events.end());
  std::printf("re-localized %.1f mm, %.2f deg off\n",
              1000 * std::hypot(fix.map_from_base.x - put_down.x, fix.map_from_base.y - put_down.y),
              std::abs(fix.map_from_base.yaw - put_down.yaw) * 180 / M_PI);
  EXPECT_TRUE(PoseNear(fix.map_from_base, put_down, kRelocalizeToleranceM, kRelocalizeToleranceRad));
  const ScanOutput after = robot.Step(put_down);
  EXPECT_EQ(after.state, LocalizerState::kTracking);
}

TEST(Localizer, ADoubtfulEstimateYieldsToTheNextTagPair) {
  RoomRobot robot;
  robot.Step(kStart);
  for (int k = 0; k < 10; ++k) robot.Step(kStart);
  robot.Carry();
  const Pose2 put_down(8.0, 2.2, 0.0);
  robot.PutDown(put_down);
  ASSERT_EQ(robot.Step(put_down, /*camera=*/false).state, LocalizerState::kDoubtful);
  robot.Step(put_down);  // The pair arrives before the doubt has lasted lost_fit_scans scans.
  ASSERT_TRUE(robot.last_tags().has_value());
  const TagOutput& fix = *robot.last_tags();
  EXPECT_EQ(fix.sighting.decision, TagDecision::kRelocalized);
  EXPECT_EQ(fix.state, LocalizerState::kTracking);
  EXPECT_TRUE(PoseNear(fix.map_from_base, put_down, kRelocalizeToleranceM, kRelocalizeToleranceRad));
  EXPECT_EQ(robot.Step(put_down).state, LocalizerState::kTracking);
}

TEST(Localizer, ACovarianceWiderThanDoubtfulSigmaIsDoubtfulNotLost) {
  for (const double doubtful_sigma : {0.0, 1e-4}) {
    AmclParams params;
    params.recovery.doubtful_sigma = doubtful_sigma;  // 1e-4: below any covariance the tiny room leaves.
    RoomRobot robot(twintag::testing::TinyRoomTags(), params);
    robot.Step(kStart);
    for (int k = 0; k < 20; ++k) {
      const ScanOutput out = robot.Step(Pose2(kStart.x + 0.02 * k, kStart.y, 0.0), /*camera=*/false);
      ASSERT_EQ(out.state, doubtful_sigma > 0.0 ? LocalizerState::kDoubtful : LocalizerState::kTracking)
          << "doubtful_sigma " << doubtful_sigma << ", scan " << k;
      ASSERT_EQ(robot.localizer().localizer().doubt_reason(),
                doubtful_sigma > 0.0 ? DoubtReason::kSigma : DoubtReason::kNone);
      ASSERT_TRUE(out.has_pose);  // Still followed and published.
    }
  }
}

TEST(Localizer, AMovedPairIsRejectedByTheLidarGate) {
  tagdb::TagDatabase moved = twintag::testing::TinyRoomTags();
  for (tagdb::TagRecord& tag : moved.tags) {
    if (tag.id == 1 || tag.id == 2) tag.map_from_tag.translation().y() += 1.0;  // Moved along the face.
  }
  RoomRobot robot(moved);
  robot.Step(kStart);
  ASSERT_TRUE(robot.last_tags().has_value());
  EXPECT_EQ(robot.last_tags()->sighting.decision, TagDecision::kGateRejected);
  EXPECT_NE(std::find(robot.last_tags()->events.begin(), robot.last_tags()->events.end(),
                      LocalizerEvent::kFixRejected),
            robot.last_tags()->events.end());
  EXPECT_EQ(robot.last_tags()->state, LocalizerState::kUninitialized);
}

TEST(Localizer, AnUnknownTagGivesNoFix) {
  RoomRobot robot;
  robot.Step(kStart, /*camera=*/false);
  auto view = twintag::testing::SynthesizeTagView(twintag::testing::TinyRoomTags(), kStart);
  ASSERT_EQ(view.size(), 2u);
  view[1].id = 99;  // Not in the database: one known tag is no pair.
  robot.localizer().AddOdometry(robot.t() + kImageOffsetS, Pose2());
  const TagOutput out = robot.localizer().AddTags(robot.t() + kImageOffsetS, view);
  EXPECT_EQ(out.sighting.decision, TagDecision::kNoFix);
  EXPECT_EQ(out.state, LocalizerState::kUninitialized);
}

TEST(Localizer, ALidarOutageIsCarriedByOdometryNotCalledLost) {
  RoomRobot robot;
  robot.Step(kStart);
  Pose2 truth = kStart;
  for (int k = 1; k <= 40; ++k) {  // 1.2 m with the first 2 s blind.
    truth = Pose2(kStart.x + 0.03 * k, kStart.y + 0.01 * k, 0.0);
    const ScanOutput out = robot.Step(truth, /*camera=*/false, /*lidar=*/k > 25);
    ASSERT_EQ(out.state, LocalizerState::kTracking) << "scan " << k;
    EXPECT_TRUE(out.events.empty()) << "scan " << k;
  }
  EXPECT_TRUE(
      PoseNear(robot.localizer().localizer().estimate(), truth, kTrackToleranceM, kTrackToleranceRad));
}

TEST(StreamingLocalizer, OdometryIsInterpolatedAtEachInputsTimeAndHeldPastItsEnd) {
  RoomRobot robot;
  StreamingLocalizer& s = robot.localizer();
  s.AddOdometry(1.0, Pose2(0.0, 0.0, 0.0));
  s.AddOdometry(2.0, Pose2(1.0, 0.0, 0.2));
  double gap = -1.0;
  EXPECT_TRUE(PoseNear(*s.OdometryAt(1.5, &gap), Pose2(0.5, 0.0, 0.1), 1e-12, 1e-12));
  EXPECT_EQ(gap, 0.0);
  EXPECT_TRUE(PoseNear(*s.OdometryAt(2.5, &gap), Pose2(1.0, 0.0, 0.2), 1e-12, 1e-12));
  EXPECT_DOUBLE_EQ(gap, 0.5);
  EXPECT_THROW(s.AddOdometry(1.5, Pose2()), InputError);
}

}  // namespace
}  // namespace twintag::localization
