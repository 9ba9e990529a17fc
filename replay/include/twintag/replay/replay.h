#pragma once
// The replay stage of `twintag localize`: a recording streamed through the
// StreamingLocalizer as a robot would deliver it (scans and images in time
// order, all odometry known up front), with observers that see every step.
// Recording the run folder, scoring against truth and the experiments'
// baselines are observers; the replay itself neither writes nor scores.

#include <optional>
#include <string>
#include <vector>

#include "twintag/common/dataset.h"
#include "twintag/localization/amcl_params.h"
#include "twintag/localization/likelihood_field.h"
#include "twintag/localization/streaming_localizer.h"
#include "twintag/localization/tag_measurement.h"
#include "twintag/mapping/occupancy_grid.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::replay {

// The tags measured in one image (detection runs before the replay, on all
// cores).
struct ImageTags {
  bool readable = true;
  int detections = 0;
  std::vector<localization::TagObservation> observations;
};

// Everything the replay reads, loaded once.
struct ReplayInputs {
  localization::AmclParams params;
  Dataset dataset;
  mapping::OccupancyGrid grid;
  localization::DistanceField field;
  std::optional<tagdb::TagDatabase> database;
  bool tags_available = false;        // A database and a camera.
  std::vector<ImageTags> image_tags;  // Per dataset image; empty without tags.
  std::vector<std::string> warnings;
  std::string odometry_scale_from = "parameters";  // Or the map folder's odometry.yaml.
  // What the estimate carried by the odometry grows by: its noise, or the alphas.
  std::string covariance_growth;
};

struct ScanStep {
  size_t index = 0;
  double t = 0.0;
  double dt = 0.0;  // Until the next scan (the last: since the previous one).
  localization::LocalizerState before = localization::LocalizerState::kUninitialized;
  const localization::ScanOutput* output = nullptr;  // State, pose and result after the scan.

  // This scan started tracking from a given pose or a converged global cloud
  // (a start from tags is an image step's kInitialized decision).
  bool StartedWithoutTags() const {
    return before == localization::LocalizerState::kUninitialized &&
           output->state == localization::LocalizerState::kTracking &&
           output->init_source != localization::InitSource::kTags;
  }
};

struct ImageStep {
  size_t index = 0;
  const ImageRecord* image = nullptr;
  const ImageTags* tags = nullptr;
  localization::LocalizerState before = localization::LocalizerState::kUninitialized;
  // Null when the image held no measured tag (the localizer was not called).
  const localization::TagOutput* output = nullptr;
  double last_scan_t = 0.0;
};

class ReplayObserver {
 public:
  virtual ~ReplayObserver() = default;
  virtual void OnStart(const ReplayInputs& /*inputs*/) {}
  virtual void OnScan(const ScanStep& /*step*/, const localization::Localizer& /*localizer*/) {}
  virtual void OnImage(const ImageStep& /*step*/, const localization::Localizer& /*localizer*/) {}
};

// Feeds inputs.dataset to the stream (which must be built on inputs' grid,
// field and database); observers are called in the order given.
void Replay(const ReplayInputs& inputs, localization::StreamingLocalizer* stream,
            const std::vector<ReplayObserver*>& observers, bool progress);

}  // namespace twintag::replay
