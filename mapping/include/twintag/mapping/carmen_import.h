#pragma once
// `twintag import carmen`: CARMEN logs (.clf / .log, optionally gzipped) to a
// twintag dataset. Reads ODOM, FLASER, RLASER and ROBOTLASER1 lines; other
// message types are counted and ignored. The ipc timestamps are kept exactly.

#include <string>
#include <vector>

namespace twintag::mapping {

enum class CarmenLaser {
  kAuto,        // FLASER if the log has any, else ROBOTLASER1.
  kFront,       // FLASER
  kRear,        // RLASER (mounted looking backwards)
  kRobotLaser,  // ROBOTLASER1
};

struct CarmenImportOptions {
  CarmenLaser laser = CarmenLaser::kAuto;
  // Malformed lines: an error naming the line, or with this a warning and a count.
  bool skip_bad_lines = false;
  // Readings at or above this are "no return" (written inf). 0 = detect the
  // log's no-return code: its largest reading when that value repeats.
  double range_max_m = 0.0;
  std::string name;  // Dataset name; default: the log's file name.
  bool overwrite = false;

  std::string Check() const;  // Empty if valid.
};

struct CarmenImportSummary {
  std::string laser_message;  // FLASER, RLASER or ROBOTLASER1.
  int odometry_lines = 0;
  int scans = 0;
  int beams = 0;
  int beam_subdivision = 1;  // The dataset's beam step is the log's / this (fractional start angles).
  double range_max_m = 0.0;
  long no_return_readings = 0;
  int out_of_order_scans = 0;         // Timestamps earlier than their predecessor in the file.
  int skipped_lines = 0;              // Malformed, with skip_bad_lines.
  int ignored_lines = 0;              // Other message types.
  std::vector<std::string> warnings;  // The first few skipped lines, with their reason.
  double duration_s = 0.0;
};

// Throws InputError (file and line) on a malformed log, JobError on write
// failures; the output folder appears only when complete.
CarmenImportSummary ImportCarmen(const std::string& log_path, const std::string& out_dir,
                                 const CarmenImportOptions& options);

}  // namespace twintag::mapping
