#pragma once
// How a localizer starts: from the first tag pair, a uniform cloud, or a pose.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "twintag/common/enum_names.h"
#include "twintag/common/pose2.h"

namespace twintag::localization {

struct InitMode {
  enum class Kind { kTags, kGlobal, kPose } kind = Kind::kTags;
  Pose2 pose;  // kPose only.
  // kPose only: the initial cloud; unset: initial_cov_xx / yy / aa.
  std::optional<Eigen::Matrix3d> covariance;
};
inline constexpr EnumName<InitMode::Kind> kInitModeKindNames[] = {
    {InitMode::Kind::kTags, "tags"},
    {InitMode::Kind::kGlobal, "global"},
    {InitMode::Kind::kPose, "pose"},
};
// "tags", "global" or "pose:X,Y,YAW" (YAW in radians); nullopt if malformed.
std::optional<InitMode> ParseInitMode(const std::string& text);

}  // namespace twintag::localization
