#include "twintag/rosmsg/scan_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "twintag/common/errors.h"

namespace twintag::rosmsg {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

RawLaserScan MakeScan(double angle_min, double increment, std::vector<float> ranges, long index = 0) {
  RawLaserScan s;
  s.t = static_cast<double>(index);
  s.angle_min = angle_min;
  s.angle_increment = increment;
  s.angle_max = angle_min + increment * (ranges.size() - 1);
  s.range_min = 0.1f;
  s.range_max = 30.0f;
  s.ranges = std::move(ranges);
  s.message_index = index;
  return s;
}

TEST(ScanGrid, Rep117ReadingsBecomeTheDatasetsNoReturnAndInvalid) {
  RangeCounts counts;
  EXPECT_EQ(ConvertRange(5.0f, 0.1f, 30.0f, &counts), 5.0f);
  EXPECT_EQ(ConvertRange(kInf, 0.1f, 30.0f, &counts), kInf);    // REP 117: nothing in range.
  EXPECT_EQ(ConvertRange(30.0f, 0.1f, 30.0f, &counts), kInf);   // A driver's no-return code.
  EXPECT_EQ(ConvertRange(81.91f, 0.1f, 80.0f, &counts), kInf);  // The CSAIL bag's code, above range_max.
  EXPECT_TRUE(std::isnan(ConvertRange(-kInf, 0.1f, 30.0f, &counts)));  // REP 117: too close.
  EXPECT_TRUE(std::isnan(ConvertRange(kNan, 0.1f, 30.0f, &counts)));
  EXPECT_TRUE(std::isnan(ConvertRange(0.05f, 0.1f, 30.0f, &counts)));  // Below range_min.
  EXPECT_TRUE(std::isnan(ConvertRange(0.0f, 0.0f, 30.0f, &counts)));   // 0 is never a distance.
  EXPECT_EQ(counts.no_return, 3);
  EXPECT_EQ(counts.invalid, 4);
}

TEST(ScanGrid, FloatAnglesBecomeTheFractionOfPiTheyRound) {
  EXPECT_EQ(AngleFromFloat(static_cast<float>(-M_PI / 2)), -M_PI / 2);
  EXPECT_EQ(AngleFromFloat(static_cast<float>(M_PI / 360)), M_PI / 360);
  EXPECT_EQ(AngleFromFloat(static_cast<float>(M_PI / 179)), M_PI / 179);  // The ACES bag's increment.
  EXPECT_EQ(AngleFromFloat(static_cast<float>(-3 * M_PI / 4)), -3 * M_PI / 4);
  // Not a fraction of pi: the float's shortest decimal.
  EXPECT_EQ(AngleFromFloat(0.123456f), 0.123456);
  EXPECT_EQ(FloatAsDecimal(0.3f), 0.3);
}

TEST(ScanGrid, ShiftedScansAreMergedOntoOneGrid) {
  const double inc = M_PI / 180;
  const std::vector<RawLaserScan> scans = {MakeScan(-10 * inc, inc, {1, 2, 3}, 0),
                                           MakeScan(-9 * inc, inc, {4, 5, 6}, 1)};
  const ScanGrid grid = FindScanGrid(scans, "x.bag", "/scan");
  EXPECT_TRUE(grid.merged);
  EXPECT_EQ(grid.beams, 4);
  EXPECT_DOUBLE_EQ(grid.angle_min, -10 * inc);
  RangeCounts counts;
  const std::vector<Scan> placed = PlaceOnGrid(scans, grid, false, &counts);
  ASSERT_EQ(placed.size(), 2u);
  EXPECT_EQ(placed[0].ranges_m[0], 1.0f);
  EXPECT_TRUE(std::isnan(placed[0].ranges_m[3]));
  EXPECT_TRUE(std::isnan(placed[1].ranges_m[0]));
  EXPECT_EQ(placed[1].ranges_m[1], 4.0f);
}

TEST(ScanGrid, AChangedSpacingOrAnOffGridStartIsRefusedNamingTheMessage) {
  const double inc = M_PI / 180;
  try {
    FindScanGrid({MakeScan(0, inc, {1, 2}, 0), MakeScan(0, 2 * inc, {1, 2}, 1)}, "x.bag", "/scan");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("topic /scan, message 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x.bag"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      FindScanGrid({MakeScan(0, inc, {1, 2}, 0), MakeScan(0.3 * inc, inc, {1, 2}, 1)}, "x.bag", "/scan"),
      InputError);
  EXPECT_THROW(FindScanGrid({MakeScan(0, -inc, {1, 2}, 0)}, "x.bag", "/scan"), InputError);
  EXPECT_THROW(FindScanGrid({}, "x.bag", "/scan"), InputError);
}

TEST(ScanGrid, AnUpsideDownLaserIsMirrored) {
  const double inc = M_PI / 4;
  const std::vector<RawLaserScan> scans = {MakeScan(-M_PI / 4, inc, {1, 2, 3})};
  const ScanGrid grid = FindScanGrid(scans, "x.bag", "/scan");
  RangeCounts counts;
  const std::vector<Scan> placed = PlaceOnGrid(scans, grid, true, &counts);
  const ScanGrid mirrored = MirrorGrid(grid);
  // Beam at +45 deg in the laser is at -45 deg in the base: first on the mirrored grid.
  EXPECT_DOUBLE_EQ(mirrored.angle_min, -M_PI / 4);
  EXPECT_EQ(placed[0].ranges_m[0], 3.0f);
  EXPECT_EQ(placed[0].ranges_m[2], 1.0f);
}

}  // namespace
}  // namespace twintag::rosmsg
