#include "twintag/localization/init_mode.h"

#include <cmath>
#include <sstream>

namespace twintag::localization {

std::optional<InitMode> ParseInitMode(const std::string& text) {
  InitMode mode;
  if (text == "tags") return mode;
  if (text == "global") {
    mode.kind = InitMode::Kind::kGlobal;
    return mode;
  }
  if (text.rfind("pose:", 0) == 0) {
    std::istringstream in(text.substr(5));
    double x = 0, y = 0, yaw = 0;
    char c1 = 0, c2 = 0;
    if (in >> x >> c1 >> y >> c2 >> yaw && c1 == ',' && c2 == ',' && in.peek() == EOF && std::isfinite(x) &&
        std::isfinite(y) && std::isfinite(yaw)) {
      mode.kind = InitMode::Kind::kPose;
      mode.pose = Pose2(x, y, NormalizeAngle(yaw));
      return mode;
    }
  }
  return std::nullopt;
}

}  // namespace twintag::localization
