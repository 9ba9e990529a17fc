#include "twintag/mapping/carmen_import.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "twintag/common/angles.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/csv.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"

namespace twintag::mapping {

namespace fs = std::filesystem;

namespace {

// gzopen reads plain files transparently, so one reader serves .clf and .clf.gz.
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), file_(gzopen(path.c_str(), "rb")) {
    if (!file_) throw InputError({path, 0, ""}, "cannot open file");
    gzbuffer(file_, 1 << 18);
  }
  ~LineReader() { gzclose(file_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool Next(std::string* line) {
    line->clear();
    char buffer[1 << 16];
    while (gzgets(file_, buffer, sizeof(buffer)) != nullptr) {
      line->append(buffer);
      if (!line->empty() && line->back() == '\n') break;
    }
    if (line->empty()) {
      int error = Z_OK;
      const char* message = gzerror(file_, &error);
      if (error != Z_OK && error != Z_STREAM_END) {
        throw InputError({path_, line_number_ + 1, ""}, std::string("read error: ") + message);
      }
      return false;
    }
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }

 private:
  std::string path_;
  gzFile file_;
  int line_number_ = 0;
};

std::vector<std::string_view> Tokens(const std::string& line) {
  std::vector<std::string_view> out;
  const std::string_view s(line);
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const size_t start = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

// A malformed line: thrown, or recorded and skipped.
struct BadLine {
  std::string message;
};

double Number(const std::vector<std::string_view>& t, size_t i, const char* what) {
  if (i >= t.size()) throw BadLine{std::string("line ends before ") + what};
  double v = 0.0;
  if (!ParseDouble(t[i], &v) || !std::isfinite(v)) {
    throw BadLine{std::string(what) + ": expected a number, got '" + std::string(t[i]) + "'"};
  }
  return v;
}

int Count(const std::vector<std::string_view>& t, size_t i, const char* what) {
  const double v = Number(t, i, what);
  if (v < 0.0 || v > 100000.0 || v != std::floor(v)) {
    throw BadLine{std::string(what) + ": expected a count, got '" + std::string(t[i]) + "'"};
  }
  return static_cast<int>(v);
}

struct RawScan {
  double t = 0.0;
  double start_angle = 0.0;
  double increment = 0.0;
  std::vector<float> ranges;
  Pose2 odom_from_base;
  std::optional<Pose2> base_from_laser;
  double max_range = 0.0;  // From ROBOTLASER1, 0 if unknown.
  int line = 0;
};

// FLASER/RLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
RawScan ParseFlaser(const std::vector<std::string_view>& t) {
  RawScan scan;
  const int n = Count(t, 1, "number of readings");
  if (n < 2) throw BadLine{"fewer than 2 readings"};
  if (t.size() != static_cast<size_t>(n) + 11) {
    throw BadLine{"expected " + std::to_string(n + 11) + " fields for " + std::to_string(n) +
                  " readings, got " + std::to_string(t.size())};
  }
  scan.ranges.resize(n);
  for (int i = 0; i < n; ++i) scan.ranges[i] = static_cast<float>(Number(t, 2 + i, "range"));
  const size_t p = 2 + n;
  // The odom_* fields are the odometry at scan time.
  scan.odom_from_base = {Number(t, p + 3, "odom_x"), Number(t, p + 4, "odom_y"),
                         Number(t, p + 5, "odom_theta")};
  scan.t = Number(t, p + 6, "ipc_timestamp");
  // 180 beams cover -90..+89 deg; 181 or 361 cover -90..+90.
  scan.increment = (n % 2 == 1) ? kPi / (n - 1) : kPi / n;
  scan.start_angle = -kPi / 2;
  return scan;
}

// ROBOTLASER1 type start fov res max_range accuracy remission_mode n r1..rn m e1..em
//   laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd_safety side_safety turn_axis
//   ipc_timestamp host logger_timestamp
RawScan ParseRobotLaser(const std::vector<std::string_view>& t) {
  RawScan scan;
  scan.start_angle = Number(t, 2, "start_angle");
  const double fov = Number(t, 3, "field_of_view");
  scan.increment = Number(t, 4, "angular_resolution");
  scan.max_range = Number(t, 5, "maximum_range");
  const int n = Count(t, 8, "num_readings");
  if (n < 2) throw BadLine{"fewer than 2 readings"};
  if (!(scan.increment > 0.0)) throw BadLine{"angular_resolution must be positive"};
  if (std::abs(scan.increment * (n - 1) - fov) > scan.increment + 1e-6 &&
      std::abs(scan.increment * n - fov) > scan.increment + 1e-6) {
    throw BadLine{"field_of_view disagrees with num_readings x angular_resolution"};
  }
  scan.ranges.resize(n);
  for (int i = 0; i < n; ++i) scan.ranges[i] = static_cast<float>(Number(t, 9 + i, "range"));
  const int m = Count(t, 9 + n, "num_remissions");
  const size_t p = 10 + n + m;
  if (t.size() != p + 14) {
    throw BadLine{"expected " + std::to_string(p + 14) + " fields, got " + std::to_string(t.size())};
  }
  const Pose2 odom_from_laser(Number(t, p, "laser_pose_x"), Number(t, p + 1, "laser_pose_y"),
                              Number(t, p + 2, "laser_pose_theta"));
  scan.odom_from_base = {Number(t, p + 3, "robot_pose_x"), Number(t, p + 4, "robot_pose_y"),
                         Number(t, p + 5, "robot_pose_theta")};
  scan.base_from_laser = scan.odom_from_base.inverse() * odom_from_laser;
  scan.t = Number(t, p + 11, "ipc_timestamp");
  return scan;
}

// ODOM x y theta tv rv accel ipc_timestamp host logger_timestamp
OdomSample ParseOdom(const std::vector<std::string_view>& t) {
  if (t.size() != 10) throw BadLine{"expected 10 fields, got " + std::to_string(t.size())};
  OdomSample s;
  s.odom_from_base = {Number(t, 1, "x"), Number(t, 2, "y"), Number(t, 3, "theta")};
  s.t = Number(t, 7, "ipc_timestamp");
  return s;
}

// The log's no-return code: its largest reading, if that exact value repeats.
double DetectRangeMax(const std::vector<RawScan>& scans) {
  float largest = 0.0f;
  for (const RawScan& s : scans) {
    for (float r : s.ranges) largest = std::max(largest, r);
  }
  long at_largest = 0, total = 0;
  for (const RawScan& s : scans) {
    for (float r : s.ranges) {
      at_largest += r >= largest - 1e-3f;
      ++total;
    }
  }
  if (total > 0 && at_largest * 1000 >= total) return largest;  // A code: readings at it are no return.
  return std::ceil(static_cast<double>(largest) + 1e-3);        // No code: every reading is real.
}

struct ParsedLog {
  std::vector<OdomSample> odometry;
  std::map<std::string, std::vector<RawScan>> scans_by_type;
};

ParsedLog ParseLog(const std::string& log_path, const CarmenImportOptions& options,
                   CarmenImportSummary* summary) {
  ParsedLog log;
  LineReader reader(log_path);
  std::string line;
  while (reader.Next(&line)) {
    const auto tokens = Tokens(line);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string type(tokens[0]);
    try {
      if (type == "ODOM") {
        log.odometry.push_back(ParseOdom(tokens));
      } else if (type == "FLASER" || type == "RLASER" || type == "ROBOTLASER1") {
        RawScan scan = type == "ROBOTLASER1" ? ParseRobotLaser(tokens) : ParseFlaser(tokens);
        scan.line = reader.line_number();
        log.scans_by_type[type].push_back(std::move(scan));
      } else {
        ++summary->ignored_lines;
      }
    } catch (const BadLine& bad) {
      if (!options.skip_bad_lines) throw InputError({log_path, reader.line_number(), type}, bad.message);
      ++summary->skipped_lines;
      if (summary->warnings.size() < 10) {
        std::string warning = log_path;
        warning += ":" + std::to_string(reader.line_number()) + ": " + type + ": " + bad.message;
        summary->warnings.push_back(std::move(warning));
      }
    }
  }
  return log;
}

std::string ChosenLaser(CarmenLaser laser, const ParsedLog& log) {
  switch (laser) {
    case CarmenLaser::kAuto:
      return log.scans_by_type.count("FLASER") ? "FLASER" : "ROBOTLASER1";
    case CarmenLaser::kFront:
      return "FLASER";
    case CarmenLaser::kRear:
      return "RLASER";
    case CarmenLaser::kRobotLaser:
      return "ROBOTLASER1";
  }
  return "FLASER";
}

struct BeamGrid {
  double start = 0.0;
  double increment = 0.0;
  int beams = 0;
  int subdivision = 1;  // Each line fills every subdivision-th beam.
};

// One beam grid for the whole log: ROBOTLASER1's start angle may change per
// line, so readings are placed on the union of all lines' bearings. When
// start angles move by a fraction of the step (a quarter, say), the grid is
// that fraction of the step.
BeamGrid CommonBeamGrid(const std::vector<RawScan>& raw, const std::string& log_path,
                        const std::string& chosen) {
  const double increment = raw.front().increment;
  double grid_start = raw.front().start_angle, grid_end = grid_start;
  for (const RawScan& s : raw) {
    if (std::abs(s.increment - increment) > 1e-9 * std::max(1.0, increment)) {
      throw InputError({log_path, s.line, chosen}, "angular resolution changes within the log");
    }
    grid_start = std::min(grid_start, s.start_angle);
    grid_end = std::max(grid_end, s.start_angle + s.increment * (s.ranges.size() - 1));
  }
  constexpr int kMaxSubdivision = 16;
  constexpr double kOnGridSteps = 1e-3;  // In steps: CARMEN writes angles with 6 digits.
  const auto off_grid = [&](int q) -> const RawScan* {
    for (const RawScan& s : raw) {
      const double offset = (s.start_angle - grid_start) / increment;
      if (std::abs(offset - std::round(offset * q) / q) > kOnGridSteps) return &s;
    }
    return nullptr;
  };
  int subdivision = 1;
  while (subdivision <= kMaxSubdivision && off_grid(subdivision)) ++subdivision;
  if (subdivision > kMaxSubdivision) {
    const RawScan* s = off_grid(kMaxSubdivision);
    throw InputError({log_path, s->line, chosen}, "start angle " + std::to_string(s->start_angle) +
                                                      " rad is not on a grid of 1/" +
                                                      std::to_string(kMaxSubdivision) +
                                                      " of the beam step from the log's first start angle");
  }
  BeamGrid grid;
  grid.start = grid_start;
  grid.increment = increment / subdivision;
  grid.beams = static_cast<int>(std::lround((grid_end - grid_start) / grid.increment)) + 1;
  grid.subdivision = subdivision;
  return grid;
}

// Precedence: the user's value, the sensor's own (ROBOTLASER1), the log's code.
double RangeMax(const std::vector<RawScan>& raw, double user_range_max_m) {
  double range_max = user_range_max_m;
  if (range_max <= 0.0) {
    for (const RawScan& s : raw) {
      if (s.max_range > 0.0) range_max = range_max > 0.0 ? std::min(range_max, s.max_range) : s.max_range;
    }
  }
  if (range_max <= 0.0) range_max = DetectRangeMax(raw);
  return range_max;
}

struct ConvertedScans {
  std::vector<Scan> scans;                // In time order.
  std::vector<OdomSample> scan_odometry;  // The odometry logged with each.
};

// Readings placed on the grid (no returns at range_max, CARMEN's 0 invalid);
// datasets are in time order, and the stable sort keeps file order among
// equal timestamps.
ConvertedScans ConvertScans(const std::vector<RawScan>& raw, const BeamGrid& grid, double range_max,
                            CarmenImportSummary* summary) {
  std::vector<Scan> scans;
  std::vector<OdomSample> scan_odometry;
  scans.reserve(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) {
    const RawScan& s = raw[k];
    if (k > 0 && s.t < raw[k - 1].t) ++summary->out_of_order_scans;
    const long first = std::lround((s.start_angle - grid.start) / grid.increment);
    Scan scan;
    scan.t = s.t;
    scan.ranges_m.assign(grid.beams, std::numeric_limits<float>::quiet_NaN());
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      float r = s.ranges[i];
      if (r >= range_max - 1e-3) {
        r = std::numeric_limits<float>::infinity();
        ++summary->no_return_readings;
      } else if (!(r > 0.0f)) {
        r = std::numeric_limits<float>::quiet_NaN();  // CARMEN writes 0 for an invalid reading.
      }
      scan.ranges_m[first + static_cast<long>(i) * grid.subdivision] = r;
    }
    scans.push_back(std::move(scan));
    scan_odometry.push_back({s.t, s.odom_from_base});
  }
  std::vector<size_t> order(scans.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scans[a].t < scans[b].t; });
  ConvertedScans out;
  for (size_t i : order) {
    out.scans.push_back(std::move(scans[i]));
    out.scan_odometry.push_back(scan_odometry[i]);
  }
  return out;
}

}  // namespace

std::string CarmenImportOptions::Check() const {
  if (!(range_max_m >= 0.0) || !std::isfinite(range_max_m)) return "--range-max must be >= 0";
  return "";
}

CarmenImportSummary ImportCarmen(const std::string& log_path, const std::string& out_dir,
                                 const CarmenImportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  CarmenImportSummary summary;
  ParsedLog log = ParseLog(log_path, options, &summary);
  const std::string chosen = ChosenLaser(options.laser, log);
  const std::vector<RawScan>& raw = log.scans_by_type[chosen];
  if (raw.empty()) throw InputError({log_path, 0, chosen}, "the log has no valid " + chosen + " lines");
  summary.laser_message = chosen;
  const BeamGrid grid = CommonBeamGrid(raw, log_path, chosen);
  summary.beams = grid.beams;
  summary.beam_subdivision = grid.subdivision;
  const double range_max = RangeMax(raw, options.range_max_m);
  summary.range_max_m = range_max;
  const ConvertedScans converted = ConvertScans(raw, grid, range_max, &summary);

  std::vector<OdomSample>& odometry = log.odometry;
  std::stable_sort(odometry.begin(), odometry.end(),
                   [](const OdomSample& a, const OdomSample& b) { return a.t < b.t; });
  if (odometry.empty()) odometry = converted.scan_odometry;  // Logs with laser lines only (CSAIL).
  summary.odometry_lines = static_cast<int>(odometry.size());
  summary.scans = static_cast<int>(converted.scans.size());
  summary.duration_s = converted.scans.back().t - converted.scans.front().t;

  DatasetInfo info;
  info.name = options.name.empty() ? fs::path(log_path).filename().string() : options.name;
  info.drive = DriveType::kDiff;
  info.laser.beams = grid.beams;
  info.laser.angle_min_rad = grid.start;
  info.laser.angle_increment_rad = grid.increment;
  info.laser.range_min_m = 0.0;
  info.laser.range_max_m = range_max;
  info.laser.height_m = 0.3;  // Not in CARMEN logs; a typical mounting.
  if (chosen == "RLASER") info.laser.base_from_laser = {0.0, 0.0, kPi};
  if (raw.front().base_from_laser) info.laser.base_from_laser = *raw.front().base_from_laser;

  AtomicDirectory out(out_dir, options.overwrite);
  const fs::path staging(out.staging_path());
  WriteDatasetInfo((staging / "dataset.yaml").string(), info);
  WriteOdometry((staging / "odom.csv").string(), odometry);
  WriteScans((staging / "scans.csv").string(), converted.scans, grid.beams);
  WriteOdometry((staging / "scan_odom.csv").string(), converted.scan_odometry);
  out.Commit();
  return summary;
}

}  // namespace twintag::mapping
