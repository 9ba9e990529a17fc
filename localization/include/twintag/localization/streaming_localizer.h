#pragma once
// The localizer as a robot runs it: odometry, scans and tag sightings arrive
// as three streams, each with its own time stamp (each in time order, in any
// interleaving). The odometry is interpolated at every scan's and every
// image's own time, so a tag fix is taken where the robot was when the image
// was exposed and carried to the current scan by the odometry in between.
// Outputs are typed: the pose with its covariance, the state, and what
// happened (events). The offline replay (`twintag localize`) and a live node
// feed the same object.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "twintag/common/enum_names.h"
#include "twintag/common/trajectory.h"
#include "twintag/localization/localizer.h"

namespace twintag::localization {

enum class LocalizerEvent {
  kInitialized,     // Started: from tags, a given pose, or a converged global cloud.
  kBecameDoubtful,  // Tracking -> doubtful: a scan that does not fit, or a grown covariance.
  kBecameLost,      // The scan stopped fitting (a kidnap, or a wrong estimate).
  kRecovered,       // Lost -> tracking from the LiDAR alone.
  kRelocalized,     // A tag fix overruled the tracked pose.
  kFixConfirmed,    // A tag fix agreed and was fused.
  kFixRejected,     // A tag fix failed the LiDAR gate or lost to the tracked pose.
};
inline constexpr EnumName<LocalizerEvent> kLocalizerEventNames[] = {
    {LocalizerEvent::kInitialized, "initialized"},
    {LocalizerEvent::kBecameLost, "became_lost"},
    {LocalizerEvent::kRecovered, "recovered"},
    {LocalizerEvent::kRelocalized, "relocalized"},
    {LocalizerEvent::kFixConfirmed, "fix_confirmed"},
    {LocalizerEvent::kFixRejected, "fix_rejected"},
    {LocalizerEvent::kBecameDoubtful, "became_doubtful"},
};
inline const char* LocalizerEventName(LocalizerEvent event) { return NameOf(kLocalizerEventNames, event); }

// The state after one input.
struct LocalizerOutput {
  double t = 0.0;
  LocalizerState state = LocalizerState::kUninitialized;
  InitSource init_source = InitSource::kNone;
  bool has_pose = false;  // A pose exists (tracking or lost).
  Pose2 map_from_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // Of map_from_base (x, y, yaw).
  // Tracking, but the scans no longer constrain some direction (Localizer::degraded).
  bool degraded = false;
  std::vector<LocalizerEvent> events;
  // How far past the newest odometry sample the input was (0 inside the
  // odometry's span): the pose is held there, not extrapolated.
  double odometry_gap_s = 0.0;
};

struct ScanOutput : LocalizerOutput {
  ScanResult scan;
};

struct TagOutput : LocalizerOutput {
  TagSightingResult sighting;
};

class StreamingLocalizer {
 public:
  // Odometry older than this behind the newest scan or image is dropped.
  static constexpr double kOdometryWindowS = 30.0;

  // As Localizer's: the setup's grid, field and database must outlive it.
  explicit StreamingLocalizer(const LocalizerSetup& setup) : localizer_(setup) {}

  // Samples must not go back in time (InputError otherwise).
  void AddOdometry(double t, const Pose2& odom_from_base);
  // The odometry at t from the stream.
  ScanOutput AddScan(double t, const Scan& scan);
  // With the odometry the recording logged with this scan (imported logs
  // whose scan stamps are unreliable: see scan_odom.csv).
  ScanOutput AddScan(double t, const Scan& scan, const Pose2& odom_from_base);
  TagOutput AddTags(double t, const std::vector<TagObservation>& tags);

  // Commands (localizer.h). A pose given for time t is carried to the last
  // scan by the odometry in between (amcl does the same with initialpose).
  void SetPose(double t, const Pose2& map_from_base, const Eigen::Matrix3d& covariance);
  void StartGlobal() { localizer_.StartGlobal(); }
  void Reset() { localizer_.Reset(); }
  void RequestUpdate() { localizer_.RequestUpdate(); }

  const Localizer& localizer() const { return localizer_; }
  // The odometry interpolated at t (held at the ends); nullopt before any.
  std::optional<Pose2> OdometryAt(double t, double* gap_s = nullptr) const;

 private:
  template <typename Output>
  void Fill(double t, LocalizerState before, Output* out) const;
  void Trim(double t);

  Localizer localizer_;
  std::vector<TimedPose2> odometry_;
  size_t dead_ = 0;
  std::optional<Pose2> odom_at_last_scan_;  // Samples at the front no longer needed.
};

}  // namespace twintag::localization
