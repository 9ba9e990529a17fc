#include <gtest/gtest.h>

#include <cmath>

#include "twintag/sim/trajectory_generator.h"

namespace twintag {
// In DriveType's namespace, where gtest's lookup finds it: the test names get
// the drive's name, not its bytes.
static void PrintTo(DriveType drive, std::ostream* os) { *os << DriveTypeName(drive); }
}  // namespace twintag

namespace twintag::sim {
namespace {

constexpr double kStopToleranceM = 0.06;
constexpr double kYawToleranceRad = 0.01;

RobotSpec Square(DriveType drive) {
  RobotSpec robot;
  robot.drive = drive;
  robot.start = {0.0, 0.0, 0.0};
  auto pass = [](double x, double y) {
    Waypoint w;
    w.position = {x, y};
    return w;
  };
  Waypoint stop;
  stop.kind = Waypoint::Kind::kStop;
  stop.position = {4.0, 0.0};
  stop.yaw_rad = M_PI / 2;
  stop.stop_s = 1.0;
  robot.path = {stop, pass(4.0, 4.0), pass(0.0, 4.0), pass(0.0, 0.0)};
  Waypoint kidnap;
  kidnap.kind = Waypoint::Kind::kKidnap;
  kidnap.kidnap_to = {2.0, 2.0, 1.0};
  kidnap.position = kidnap.kidnap_to.translation();
  kidnap.carried_s = 2.0;
  robot.path.push_back(kidnap);
  robot.path.push_back(pass(3.0, 2.0));
  return robot;
}

class TrajectoryTest : public ::testing::TestWithParam<DriveType> {};

TEST_P(TrajectoryTest, ReachesStopsWithinLimitsAndRecordsKidnaps) {
  const RobotSpec robot = Square(GetParam());
  const TruthTrajectory truth = GenerateTrajectory(robot, "test");
  ASSERT_GT(truth.samples.size(), 100u);

  // The stop waypoint is reached and the robot turns to the requested yaw.
  bool reached = false;
  for (const TruthSample& s : truth.samples) {
    if ((s.map_from_base.translation() - Eigen::Vector2d(4.0, 0.0)).norm() < kStopToleranceM &&
        std::abs(NormalizeAngle(s.map_from_base.yaw - M_PI / 2)) < kYawToleranceRad) {
      reached = true;
    }
  }
  EXPECT_TRUE(reached);

  // Speeds and accelerations respect the limits (between teleports).
  for (size_t i = 1; i < truth.samples.size(); ++i) {
    const TruthSample& a = truth.samples[i - 1];
    const TruthSample& b = truth.samples[i];
    if (b.teleported) continue;
    const double speed = (b.map_from_base.translation() - a.map_from_base.translation()).norm() / truth.dt_s;
    EXPECT_LE(speed, robot.max_speed_mps * 1.01 + 1e-9) << "at t = " << b.t;
    EXPECT_LE(std::abs(b.yaw_rate_radps), robot.max_yaw_rate_radps + 1e-9);
    EXPECT_LE(std::abs(b.forward_mps - a.forward_mps), robot.max_accel_mps2 * truth.dt_s + 1e-9);
    if (GetParam() == DriveType::kDiff) {
      EXPECT_EQ(b.lateral_mps, 0.0);
    }
  }

  ASSERT_EQ(truth.kidnaps.size(), 1u);
  const Kidnap& k = truth.kidnaps[0];
  EXPECT_NEAR(k.t_end - k.t_start, 2.0, 2 * truth.dt_s);
  EXPECT_NEAR(truth.PoseAt(k.t_start + 0.5).x, 2.0, 1e-9);
  EXPECT_NEAR(truth.PoseAt(k.t_start - 1e-3).x, 0.0, 0.1);
  // The path continues to the last waypoint.
  EXPECT_NEAR(truth.samples.back().map_from_base.x, 3.0, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Drives, TrajectoryTest, ::testing::Values(DriveType::kDiff, DriveType::kOmni));

}  // namespace
}  // namespace twintag::sim
