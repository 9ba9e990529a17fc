#include "twintag/rosmsg/scan_grid.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <unordered_map>

#include "twintag/common/angles.h"
#include "twintag/common/errors.h"

namespace twintag::rosmsg {

namespace {

// Float32 message fields: an identical sensor setting gives identical bits,
// a re-configured one differs far more than this.
constexpr double kIncrementRelativeTolerance = 1e-5;
constexpr double kGridOffsetToleranceBeams = 1e-3;

std::string Where(const std::string& topic, const RawLaserScan& s) {
  return "topic " + topic + ", message " + std::to_string(s.message_index) + " (t=" + std::to_string(s.t) +
         ")";
}

// k pi / D for the smallest D that rounds to `angle` (see AngleFromFloat).
double AngleSearch(float angle) {
  for (int d = 1; d <= 1440; ++d) {
    const double k = std::round(static_cast<double>(angle) * d / kPi);
    if (k == 0.0) continue;
    const double candidate = k * kPi / d;
    const float rounded = static_cast<float>(candidate);
    // Drivers compute in float too (e.g. (max - min) / (n - 1)): one step off.
    if (rounded == angle || std::nextafter(rounded, angle) == angle) return candidate;
  }
  return FloatAsDecimal(angle);
}

}  // namespace

double FloatAsDecimal(float value) {
  if (!std::isfinite(value)) return value;
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer) - 1, value);
  *result.ptr = '\0';
  return std::strtod(buffer, nullptr);
}

double AngleFromFloat(float angle) {
  if (!std::isfinite(angle)) return angle;
  if (angle == 0.0f) return 0.0;
  // Every message of a bag repeats the same few angles.
  thread_local std::unordered_map<float, double> known;
  if (const auto hit = known.find(angle); hit != known.end()) return hit->second;
  const double value = AngleSearch(angle);
  if (known.size() < 4096) known.emplace(angle, value);
  return value;
}

float ConvertRange(float range, float range_min, float range_max, RangeCounts* counts) {
  constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (std::isnan(range)) {
    ++counts->invalid;
    return kNan;
  }
  if (range == kInf) {
    ++counts->no_return;
    return kInf;
  }
  if (range == -kInf || !(range > 0.0f) || range < range_min) {  // Too close or invalid (0 = invalid).
    ++counts->invalid;
    return kNan;
  }
  // At or beyond range_max: the driver's no-return code (ACES writes 50.0 =
  // range_max, the CSAIL bag 81.91 > range_max 80), as the CARMEN import reads it.
  if (range >= range_max - kNoReturnCodeTolerance) {
    ++counts->no_return;
    return kInf;
  }
  return range;
}

ScanGrid FindScanGrid(const std::vector<RawLaserScan>& scans, const std::string& bag,
                      const std::string& topic) {
  if (scans.empty()) throw InputError({bag, 0, ""}, "topic " + topic + " has no LaserScan messages");
  const RawLaserScan& first = scans.front();
  ScanGrid grid;
  grid.angle_increment = first.angle_increment;
  if (!(grid.angle_increment > 0.0) || !std::isfinite(grid.angle_increment)) {
    throw InputError({bag, 0, "angle_increment"},
                     Where(topic, first) + ": angle_increment must be positive, got " +
                         std::to_string(first.angle_increment) +
                         " (a clockwise scanner: reverse it in the driver, or file an issue)");
  }
  double grid_start = first.angle_min, grid_end = first.angle_min;
  for (const RawLaserScan& s : scans) {
    if (!std::isfinite(s.angle_min)) {
      throw InputError({bag, 0, "angle_min"}, Where(topic, s) + ": angle_min is not finite");
    }
    if (s.ranges.size() < 2) {
      throw InputError({bag, 0, "ranges"}, Where(topic, s) + ": fewer than 2 ranges");
    }
    if (std::abs(s.angle_increment - grid.angle_increment) >
        kIncrementRelativeTolerance * grid.angle_increment) {
      throw InputError({bag, 0, "angle_increment"},
                       Where(topic, s) + ": angle_increment " + std::to_string(s.angle_increment) +
                           " differs from the first message's " + std::to_string(grid.angle_increment) +
                           "; one dataset holds one beam spacing (split the bag where the driver changed)");
    }
    const double offset = (s.angle_min - first.angle_min) / grid.angle_increment;
    if (std::abs(offset - std::round(offset)) > kGridOffsetToleranceBeams) {
      throw InputError({bag, 0, "angle_min"},
                       Where(topic, s) + ": angle_min " + std::to_string(s.angle_min) +
                           " is not on the beam grid of the first message (angle_min " +
                           std::to_string(first.angle_min) + ", increment " +
                           std::to_string(grid.angle_increment) + ")");
    }
    grid_start = std::min(grid_start, s.angle_min);
    grid_end = std::max(grid_end, s.angle_min + grid.angle_increment * (s.ranges.size() - 1));
    if (s.angle_min != first.angle_min || s.ranges.size() != first.ranges.size()) grid.merged = true;
  }
  grid.angle_min = grid_start;
  grid.beams = static_cast<int>(std::lround((grid_end - grid_start) / grid.angle_increment)) + 1;
  if (grid.angle_increment * (grid.beams - 1) > 2.0 * kPi + 1e-6) {
    throw InputError({bag, 0, "angle_increment"}, "topic " + topic +
                                                      ": the scans' beams span more than 360 degrees (" +
                                                      std::to_string(grid.beams) + " beams of " +
                                                      std::to_string(grid.angle_increment) + " rad)");
  }
  return grid;
}

ScanGrid MirrorGrid(const ScanGrid& grid) {
  ScanGrid mirrored = grid;
  mirrored.angle_min = -(grid.angle_min + grid.angle_increment * (grid.beams - 1));
  return mirrored;
}

std::vector<Scan> PlaceOnGrid(const std::vector<RawLaserScan>& scans, const ScanGrid& grid, bool mirrored,
                              RangeCounts* counts) {
  std::vector<Scan> out;
  out.reserve(scans.size());
  for (const RawLaserScan& s : scans) {
    Scan scan;
    scan.t = s.t;
    scan.ranges_m.assign(grid.beams, std::numeric_limits<float>::quiet_NaN());
    const long first = std::lround((s.angle_min - grid.angle_min) / grid.angle_increment);
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      const long beam = first + static_cast<long>(i);
      const long slot = mirrored ? grid.beams - 1 - beam : beam;
      scan.ranges_m[slot] = ConvertRange(s.ranges[i], s.range_min, s.range_max, counts);
    }
    out.push_back(std::move(scan));
  }
  return out;
}

}  // namespace twintag::rosmsg
