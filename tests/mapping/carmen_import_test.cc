#include "twintag/mapping/carmen_import.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/scan_preprocessing.h"

namespace twintag::mapping {
namespace {

namespace fs = std::filesystem;
using twintag::testing::SharedDataDir;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

// FLASER with 4 readings (odd/even rules are tested separately).
std::string Flaser(double t, std::vector<double> ranges, double x = 0.0) {
  std::string line = "FLASER " + std::to_string(ranges.size());
  for (double r : ranges) line += " " + std::to_string(r);
  const std::string pose = std::to_string(x) + " 0 0";
  line += " " + pose + " " + pose + " " + std::to_string(t) + " host " + std::to_string(t) + "\n";
  return line;
}

std::string Odom(double t, double x) {
  return "ODOM " + std::to_string(x) + " 0 0 0 0 0 " + std::to_string(t) + " host " + std::to_string(t) +
         "\n";
}

CarmenImportOptions Quiet() { return CarmenImportOptions(); }

TEST(CarmenImport, FlaserAndOdomWithOutOfOrderScans) {
  TempDir dir;
  WriteText(dir / "log.clf", "# comment\nPARAM robot_width 0.5\n" + Odom(10.0, 0.0) +
                                 Flaser(10.0, {1, 2, 3, 4}) + Odom(10.2, 0.2) +
                                 Flaser(10.3, {1, 2, 3, 4}, 0.3) + Flaser(10.25, {5, 6, 7, 8}, 0.25) +
                                 Odom(10.4, 0.4));
  const CarmenImportSummary s = ImportCarmen(dir / "log.clf", dir / "out", Quiet());
  EXPECT_EQ(s.scans, 3);
  EXPECT_EQ(s.beams, 4);
  EXPECT_EQ(s.out_of_order_scans, 1);
  EXPECT_EQ(s.ignored_lines, 1);
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_NEAR(d.info.laser.angle_min_rad, -M_PI / 2, 1e-12);
  EXPECT_NEAR(d.info.laser.angle_increment_rad, M_PI / 4, 1e-12);  // Even count: -90 .. +45 deg.
  ASSERT_EQ(d.scans.size(), 3u);
  EXPECT_DOUBLE_EQ(d.scans[1].t, 10.25);  // Sorted by time...
  ASSERT_TRUE(d.scan_odometry.has_value());
  EXPECT_NEAR((*d.scan_odometry)[1].odom_from_base.x, 0.25, 1e-9);  // ...with the odometry logged with it.
  EXPECT_FLOAT_EQ(d.scans[1].ranges_m[0], 5.0f);
  EXPECT_EQ(d.odometry.size(), 3u);
}

TEST(CarmenImport, OddBeamCountsSpanTheHalfCircle) {
  TempDir dir;
  WriteText(dir / "log.clf", Flaser(1.0, {1, 2, 3, 4, 5}) + Flaser(2.0, {1, 2, 3, 4, 5}));
  ImportCarmen(dir / "log.clf", dir / "out", Quiet());
  const DatasetInfo info = ReadDatasetInfo(dir / "out/dataset.yaml");
  EXPECT_NEAR(info.laser.angle_min_rad + 4 * info.laser.angle_increment_rad, M_PI / 2, 1e-9);
}

TEST(CarmenImport, RobotLaserWithChangingStartAngleSharesOneGrid) {
  TempDir dir;
  // type start fov res max accuracy remission n r... m e... laser(x y th) robot(x y th) tv rv fwd side turn t
  // host t
  auto robotlaser = [](double t, double start, int n) {
    std::string line = "ROBOTLASER1 0 " + std::to_string(start) + " " + std::to_string(0.1 * (n - 1)) +
                       " 0.1 30 0.01 0 " + std::to_string(n);
    for (int i = 0; i < n; ++i) line += " 2.0";
    line += " 0 1.1 0.0 0.0 1.0 0.0 0.0 0 0 0 0 0 " + std::to_string(t) + " host " + std::to_string(t) + "\n";
    return line;
  };
  WriteText(dir / "log.clf", robotlaser(1.0, -0.2, 5) + robotlaser(2.0, 0.0, 5));
  const CarmenImportSummary s = ImportCarmen(dir / "log.clf", dir / "out", Quiet());
  EXPECT_EQ(s.laser_message, "ROBOTLASER1");
  EXPECT_EQ(s.beams, 7);  // -0.2 .. +0.4 in 0.1 steps.
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_NEAR(d.info.laser.angle_min_rad, -0.2, 1e-9);
  EXPECT_NEAR(d.info.laser.base_from_laser.x, 0.1, 1e-9);  // Laser at 1.1, robot at 1.0.
  EXPECT_DOUBLE_EQ(d.info.laser.range_max_m, 30.0);
  EXPECT_TRUE(std::isnan(d.scans[0].ranges_m[5]));  // First scan ends at +0.2.
  EXPECT_TRUE(std::isnan(d.scans[1].ranges_m[0]));  // Second starts at 0.0.
  EXPECT_FLOAT_EQ(d.scans[1].ranges_m[2], 2.0f);
}

// Start angles of -90, -89.75, -89.5 and -89.25 deg with a 1 deg step: one
// grid of quarter steps, every reading at the bearing it was written with.
TEST(CarmenImport, RobotLaserWithQuarterStepStartAnglesKeepsExactBearings) {
  TempDir dir;
  constexpr double kDeg = M_PI / 180.0;
  constexpr double kBearingToleranceRad = 1e-8;  // The log is written with 10 decimals.
  constexpr int kReadings = 181;
  // Each reading's range encodes its bearing, so the dataset's bearing can be checked against it.
  const auto range_of = [](double bearing_rad) { return 20.0 + 10.0 * bearing_rad; };
  constexpr double kRangeToleranceM = 6e-5;  // scans.csv keeps 0.1 mm: 6e-6 rad, a beam is 4.4e-3.
  std::string log;
  char number[96];
  for (int k = 0; k < 8; ++k) {
    const double start = (-90.0 + 0.25 * (k % 4)) * kDeg;
    std::snprintf(number, sizeof(number), "%.10f %.10f %.10f", start, (kReadings - 1) * kDeg, kDeg);
    std::string line = "ROBOTLASER1 0 " + std::string(number) + " 50 0.01 0 " + std::to_string(kReadings);
    for (int i = 0; i < kReadings; ++i) {
      std::snprintf(number, sizeof(number), " %.10f", range_of(start + i * kDeg));
      line += number;
    }
    const std::string t = std::to_string(1.0 + 0.1 * k);
    line += " 0 0.1 0.0 0.0 0.0 0.0 0.0 0 0 0 0 0 " + t + " host " + t + "\n";
    log += line;
  }
  WriteText(dir / "log.clf", log);
  const CarmenImportSummary s = ImportCarmen(dir / "log.clf", dir / "out", Quiet());
  EXPECT_EQ(s.beam_subdivision, 4);
  EXPECT_EQ(s.beams, 4 * (kReadings - 1) + 4);  // -90 .. +90.75 deg in quarter steps.
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_NEAR(d.info.laser.angle_increment_rad, 0.25 * kDeg, kBearingToleranceRad);
  for (size_t k = 0; k < d.scans.size(); ++k) {
    int measured = 0;
    for (int j = 0; j < d.info.laser.beams; ++j) {
      const float r = d.scans[k].ranges_m[j];
      if (std::isnan(r)) continue;
      ++measured;
      // The range says which bearing it was written for.
      EXPECT_NEAR(r, range_of(d.info.laser.BearingOf(j)), kRangeToleranceM) << "scan " << k << " beam " << j;
    }
    EXPECT_EQ(measured, kReadings) << "scan " << k;
    // Its first reading sits on the start angle it was logged with.
    const int first = static_cast<int>(k % 4);
    EXPECT_NEAR(d.info.laser.BearingOf(first), (-90.0 + 0.25 * first) * kDeg, kBearingToleranceRad);
    EXPECT_FALSE(std::isnan(d.scans[k].ranges_m[first]));
    // The map builder's filter sees every reading, none of the unmeasured beams.
    ScanFilterOptions filter;
    filter.voxel_size_m = 0.0;
    filter.max_range_m = 50.0;
    const FilteredScan points = FilterScan(d.scans[k], d.info.laser, filter);
    EXPECT_EQ(points.hits_in_base.size(), static_cast<size_t>(kReadings));
    EXPECT_EQ(points.invalid_beams, d.info.laser.beams - kReadings);
  }
}

TEST(CarmenImport, StartAnglesOffEveryFineGridAreRefusedByLine) {
  TempDir dir;
  auto robotlaser = [](double t, double start) {
    std::string line = "ROBOTLASER1 0 " + std::to_string(start) + " 0.4 0.1 30 0.01 0 5 2 2 2 2 2";
    line += " 0 0.1 0.0 0.0 0.0 0.0 0.0 0 0 0 0 0 " + std::to_string(t) + " host " + std::to_string(t) + "\n";
    return line;
  };
  // 0.0123 rad is 0.123 of the 0.1 rad step: on no grid of up to 1/16 step.
  WriteText(dir / "log.clf", robotlaser(1.0, 0.0) + robotlaser(2.0, 0.0123));
  try {
    ImportCarmen(dir / "log.clf", dir / "out", Quiet());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_NE(std::string(e.what()).find("not on a grid"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(CarmenImport, RepeatedLargestReadingIsNoReturn) {
  TempDir dir;
  std::string log;
  for (int i = 0; i < 10; ++i) log += Flaser(i, {81.91, 3.0, 81.91, 0.0});
  WriteText(dir / "log.clf", log);
  const CarmenImportSummary s = ImportCarmen(dir / "log.clf", dir / "out", Quiet());
  EXPECT_NEAR(s.range_max_m, 81.91, 1e-3);
  EXPECT_EQ(s.no_return_readings, 20);
  const Dataset d = Dataset::Load(dir / "out");
  EXPECT_TRUE(std::isinf(d.scans[0].ranges_m[0]));
  EXPECT_TRUE(std::isnan(d.scans[0].ranges_m[3]));  // 0 = invalid in CARMEN.
}

TEST(CarmenImport, MalformedLineNamesItsLineUnlessSkipped) {
  TempDir dir;
  WriteText(dir / "log.clf", Flaser(1.0, {1, 2, 3, 4}) + "FLASER 4 1 2 3\n" + Flaser(2.0, {1, 2, 3, 4}) +
                                 "ODOM 1 2 x 0 0 0 3 host 3\n");
  try {
    ImportCarmen(dir / "log.clf", dir / "out", Quiet());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().field, "FLASER");
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  CarmenImportOptions skip;
  skip.skip_bad_lines = true;
  const CarmenImportSummary s = ImportCarmen(dir / "log.clf", dir / "out", skip);
  EXPECT_EQ(s.skipped_lines, 2);
  EXPECT_EQ(s.scans, 2);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_NE(s.warnings[1].find(":4: ODOM: theta"), std::string::npos) << s.warnings[1];
}

TEST(CarmenImport, ReadsGzipAndRejectsLogsWithoutScans) {
  TempDir dir;
  gzFile gz = gzopen((dir / "log.clf.gz").c_str(), "wb");
  const std::string text = Flaser(1.0, {1, 2, 3, 4}) + Flaser(2.0, {1, 2, 3, 4});
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  EXPECT_EQ(ImportCarmen(dir / "log.clf.gz", dir / "out", Quiet()).scans, 2);
  WriteText(dir / "odom-only.clf", Odom(1.0, 0.0));
  EXPECT_THROW(ImportCarmen(dir / "odom-only.clf", dir / "out2", Quiet()), InputError);
  EXPECT_FALSE(fs::exists(dir / "out2"));
  EXPECT_THROW(ImportCarmen(dir / "missing.clf", dir / "out3", Quiet()), InputError);
}

TEST(CarmenImport, RealCsailLog) {
  const std::string shared = SharedDataDir();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent; real-log import skipped";
  TempDir dir;
  const CarmenImportSummary s = ImportCarmen(shared + "/freiburg/mit-csail.clf", dir / "csail", Quiet());
  EXPECT_EQ(s.scans, 1988);
  EXPECT_EQ(s.beams, 361);
  EXPECT_EQ(s.skipped_lines, 0);
  EXPECT_NEAR(s.range_max_m, 81.91, 1e-3);
}

}  // namespace
}  // namespace twintag::mapping
