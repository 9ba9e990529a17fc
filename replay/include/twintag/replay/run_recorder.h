#pragma once
// What a run folder holds, gathered step by step: the poses, one
// diagnostics row per scan, the tag fixes, the counters, particle snapshots
// (written as they are taken: a long run's clouds do not fit in memory) and
// the warnings about images and unknown tags.

#include <set>
#include <string>
#include <vector>

#include "twintag/replay/replay.h"
#include "twintag/replay/run_folder.h"

namespace twintag::replay {

struct SnapshotOptions {
  int every = 0;              // Every N filter updates; 0 = none.
  std::vector<double> times;  // After the first scan at or after each (sorted on use).
  std::string dir;            // Where to write them (created on the first).
};

class RunRecorder : public ReplayObserver {
 public:
  static constexpr int kMaxImageWarnings = 5;

  RunRecorder(const ReplayInputs& inputs, SnapshotOptions snapshots);

  void OnScan(const ScanStep& step, const localization::Localizer& localizer) override;
  void OnImage(const ImageStep& step, const localization::Localizer& localizer) override;

  // The counters with the update-time statistics filled in.
  RunCounts Counts() const;
  const std::vector<TimedPose2>& poses() const { return poses_; }
  const std::vector<DiagnosticsRow>& diagnostics() const { return diagnostics_; }
  const std::vector<FixRow>& fixes() const { return fixes_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void Started(double t);
  void Snapshot(const std::string& name, double t, const localization::Localizer& localizer);

  const ReplayInputs& inputs_;
  SnapshotOptions snapshots_;
  size_t next_snapshot_time_ = 0;
  RunCounts counts_;
  std::vector<double> update_ms_;
  std::vector<double> scan_cpu_ms_;  // Per scan.
  std::vector<TimedPose2> poses_;
  std::vector<DiagnosticsRow> diagnostics_;
  std::vector<FixRow> fixes_;
  std::vector<std::string> warnings_;
  std::set<int> unknown_ids_;
};

}  // namespace twintag::replay
