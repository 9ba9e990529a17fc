#include "twintag/replay/replay.h"

#include "twintag/common/progress.h"

namespace twintag::replay {

using localization::LocalizerState;

void Replay(const ReplayInputs& inputs, localization::StreamingLocalizer* stream,
            const std::vector<ReplayObserver*>& observers, bool progress) {
  const Dataset& dataset = inputs.dataset;
  for (ReplayObserver* o : observers) o->OnStart(inputs);
  for (const OdomSample& o : dataset.odometry) stream->AddOdometry(o.t, o.odom_from_base);
  const localization::Localizer& localizer = stream->localizer();
  const size_t n_scans = dataset.scans.size();
  const size_t n_images = inputs.image_tags.size();
  Progress bar("localizing", static_cast<long>(n_scans), progress);
  double last_scan_t = n_scans > 0 ? dataset.scans.front().t : 0.0;
  size_t si = 0, ii = 0;
  while (si < n_scans || ii < n_images) {
    const bool take_scan = ii >= n_images || (si < n_scans && dataset.scans[si].t <= dataset.images[ii].t);
    if (take_scan) {
      const Scan& scan = dataset.scans[si];
      ScanStep step;
      step.index = si;
      step.t = scan.t;
      step.dt = si + 1 < n_scans ? dataset.scans[si + 1].t - scan.t : scan.t - last_scan_t;
      step.before = localizer.state();
      const localization::ScanOutput output =
          dataset.scan_odometry ? stream->AddScan(scan.t, scan, (*dataset.scan_odometry)[si].odom_from_base)
                                : stream->AddScan(scan.t, scan);
      step.output = &output;
      for (ReplayObserver* o : observers) o->OnScan(step, localizer);
      last_scan_t = scan.t;
      ++si;
      if (si % 256 == 0) bar.Update(static_cast<long>(si));
    } else {
      ImageStep step;
      step.index = ii;
      step.image = &dataset.images[ii];
      step.tags = &inputs.image_tags[ii];
      step.before = localizer.state();
      step.last_scan_t = last_scan_t;
      std::optional<localization::TagOutput> output;
      if (step.tags->readable && !step.tags->observations.empty()) {
        output = stream->AddTags(step.image->t, step.tags->observations);
        step.output = &*output;
      }
      for (ReplayObserver* o : observers) o->OnImage(step, localizer);
      ++ii;
    }
  }
  bar.Update(static_cast<long>(n_scans));
  bar.Finish();
}

}  // namespace twintag::replay
