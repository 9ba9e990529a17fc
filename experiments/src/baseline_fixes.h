#pragma once
// The experiments' baselines, computed beside a replay (never by the
// runtime job): on every image with measured tags, the single-tag fix of each
// known tag, and with three or more known tags every pair's dual fix alone,
// which the multi-tag experiment compares with the least-squares fit.

#include <vector>

#include "twintag/localization/tag_fix.h"
#include "twintag/replay/replay.h"

namespace twintag::experiments {

struct BaselineFix {
  double t = 0.0;                                                           // The image's time.
  localization::TagFixMethod method = localization::TagFixMethod::kSingle;  // kSingle or kDual.
  Pose2 map_from_base;
  std::vector<int> tags;
};

class BaselineFixes : public replay::ReplayObserver {
 public:
  explicit BaselineFixes(const localization::TagFixOptions& fix_options) : fix_options_(fix_options) {}

  void OnStart(const replay::ReplayInputs& inputs) override;
  void OnImage(const replay::ImageStep& step, const localization::Localizer& localizer) override;

  const std::vector<BaselineFix>& fixes() const { return fixes_; }

 private:
  localization::TagFixOptions fix_options_;
  const tagdb::TagDatabase* database_ = nullptr;
  std::vector<BaselineFix> fixes_;
};

}  // namespace twintag::experiments
