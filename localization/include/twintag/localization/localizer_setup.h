#pragma once
// What a localizer is built from, in one place: the map and its distance
// field, the tag database, the laser's geometry, the parameters (the drive's
// motion model among them), the tag fix's options, how to start and the
// random seed. The three layers (Localizer, StreamingLocalizer,
// live::LiveLocalizer) each take one.

#include <cstdint>
#include <string>

#include "twintag/common/dataset.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/init_mode.h"
#include "twintag/localization/tag_fix.h"

namespace twintag::mapping {
class OccupancyGrid;
}
namespace twintag::tagdb {
struct TagDatabase;
}

namespace twintag::localization {

class DistanceField;

struct LocalizerSetup {
  // Not owned; they must outlive the localizer.
  const mapping::OccupancyGrid* grid = nullptr;
  const DistanceField* field = nullptr;
  const tagdb::TagDatabase* database = nullptr;  // Null: LiDAR only.
  // The scans' geometry (live::LiveLocalizer takes it from the first scan).
  LaserSpec laser;
  AmclParams params;  // params.motion.robot_model_type is the drive's model.
  TagFixOptions fix;
  InitMode init;
  uint64_t seed = 1;

  // Empty if valid, else what is missing or the first bad parameter.
  std::string Check() const;
};

}  // namespace twintag::localization
