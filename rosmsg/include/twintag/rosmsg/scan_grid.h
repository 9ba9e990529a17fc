#pragma once
// LaserScan geometry and readings to the dataset's conventions, without ROS
// types: one beam grid for a whole bag, and REP 117 readings mapped to the
// dataset's inf (no return) and nan (invalid).

#include <string>
#include <vector>

#include "twintag/common/dataset.h"

namespace twintag::rosmsg {

// One LaserScan message as read from the bag.
struct RawLaserScan {
  double t = 0.0;
  double angle_min = 0.0;
  double angle_max = 0.0;
  double angle_increment = 0.0;
  float range_min = 0.0f;
  float range_max = 0.0f;
  std::vector<float> ranges;
  long message_index = 0;  // Position on its topic, for messages.
};

struct RangeCounts {
  long no_return = 0;  // +Inf, or at / beyond range_max (a driver's no-return code).
  long invalid = 0;    // NaN, -Inf (too close), 0, below range_min.
};

// Readings from this close to range_max upwards are a driver's "no return"
// code (as in the CARMEN import); REP 117 asks for +Inf, many drivers write
// range_max or a code above it.
inline constexpr float kNoReturnCodeTolerance = 1e-3f;

// A message's float32 field as the double its shortest decimal spells
// (0.3f -> 0.3, not 0.300000011920929), so dataset.yaml says what the bag says.
double FloatAsDecimal(float value);

// A float32 angle as the double the driver most likely computed: k*pi/D for
// the smallest D <= 1440 whose float is the bag's float or one float step
// from it (a float carries 7 digits; -pi/2, pi/360 and 0.25 deg are what
// scanners are built to), else FloatAsDecimal. The result is within the bag's
// own precision either way; it only keeps float rounding (1e-8 rad, which
// moves the CSAIL map's relations error by 5%) out of the geometry.
double AngleFromFloat(float angle);

// One reading in the dataset's convention.
float ConvertRange(float range, float range_min, float range_max, RangeCounts* counts);

struct ScanGrid {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  int beams = 0;
  bool merged = false;  // Messages had different angle_min (placed on the union grid).
};

// The grid all scans share: one angle_increment, angle_min on its multiples.
// Throws InputError naming the bag, the topic and the first message that fits
// no grid.
ScanGrid FindScanGrid(const std::vector<RawLaserScan>& scans, const std::string& bag,
                      const std::string& topic);

// Each scan on `grid` (nan where a message has no beam). With `mirrored`
// (a laser mounted upside down) the beam order is reversed and the grid's
// bearings negated, so the dataset's bearings are counter-clockwise about the
// base's up axis.
std::vector<Scan> PlaceOnGrid(const std::vector<RawLaserScan>& scans, const ScanGrid& grid, bool mirrored,
                              RangeCounts* counts);
// The grid as seen after mirroring.
ScanGrid MirrorGrid(const ScanGrid& grid);

}  // namespace twintag::rosmsg
