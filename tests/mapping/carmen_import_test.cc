#include "twintag/mapping/carmen_import.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"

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
