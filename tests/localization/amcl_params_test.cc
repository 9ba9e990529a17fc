#include "twintag/localization/amcl_params.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::localization {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

// The map folder's odometry.yaml gives the starting odometry scale unless
// the parameters do; a file that does not read is reported and left out.
// The odometry's noise the commissioning drive learnt: taken from the map
// folder unless the parameters give it, and with it the scale's own error
// (its noise over the travel it was learnt on).
TEST(AmclParams, MapFolderOdometryNoiseUnlessTheParametersGiveIt) {
  TempDir dir;
  const std::string map_yaml = dir / "map.yaml";
  WriteText(dir / "odometry.yaml",
            "format: twintag-odometry\nversion: 1\ndistance_scale: 0.99\ncalibrated_travel_m: 100\n"
            "noise: {along_per_sqrt_m: 0.02, lateral_per_sqrt_m: 0.003, yaw_per_sqrt_m: 0.005, "
            "yaw_per_sqrt_rad: 0.01, segments: 90}\n");
  AmclParams from_map;
  EXPECT_FALSE(from_map.motion.odometry_noise_known());
  const std::string line = ApplyMapOdometryCalibration(map_yaml, &from_map);
  EXPECT_NE(line.find("0.0200 m along"), std::string::npos) << line;
  EXPECT_TRUE(from_map.motion.odometry_noise_known());
  EXPECT_EQ(from_map.motion.odometry_lateral_sigma, 0.003);
  EXPECT_EQ(from_map.motion.odometry_yaw_sigma_per_m, 0.005);
  EXPECT_EQ(from_map.motion.odometry_yaw_sigma_per_rad, 0.01);
  EXPECT_NEAR(from_map.motion.odometry_scale_sigma, 0.002, 1e-12);  // 0.02 / sqrt(100 m).
  AmclParams given;                                                 // twintag: {odometry_along_sigma: 0.05}
  given.motion.odometry_along_sigma = 0.05;
  given.motion.odometry_noise_given = true;
  EXPECT_NE(ApplyMapOdometryCalibration(map_yaml, &given).find("0.9900"), std::string::npos);
  EXPECT_EQ(given.motion.odometry_along_sigma, 0.05);
  EXPECT_EQ(given.motion.odometry_lateral_sigma, 0.0);
  AmclParams lateral_only;
  lateral_only.motion.odometry_lateral_sigma = 0.01;
  lateral_only.motion.odometry_noise_given = true;
  EXPECT_NE(lateral_only.Check().find("odometry_along_sigma"),
            std::string::npos);  // Along must come with it.
  AmclParams no_sigma;
  no_sigma.motion.odometry_scale_sigma = 0.0;
  EXPECT_NE(no_sigma.Check().find("odometry_scale_sigma"), std::string::npos);
}

TEST(AmclParams, MapFolderOdometryScaleUnlessTheParametersGiveOne) {
  TempDir dir;
  const std::string map_yaml = dir / "map.yaml";
  AmclParams none;
  EXPECT_EQ(ApplyMapOdometryCalibration(map_yaml, &none), "");
  EXPECT_EQ(none.motion.odometry_scale, 1.0);
  WriteText(dir / "odometry.yaml",
            "format: twintag-odometry\nversion: 1\ndistance_scale: 0.99\ncalibrated_travel_m: 63\n");
  AmclParams from_map;
  EXPECT_NE(ApplyMapOdometryCalibration(map_yaml, &from_map).find("0.9900"), std::string::npos);
  EXPECT_EQ(from_map.motion.odometry_scale, 0.99);
  EXPECT_EQ(from_map.motion.odometry_scale_prior_m, 63.0);
  AmclParams given;  // twintag: {odometry_scale: 1.02}
  given.motion.odometry_scale = 1.02;
  given.motion.odometry_scale_given = true;
  EXPECT_EQ(ApplyMapOdometryCalibration(map_yaml, &given), "");
  EXPECT_EQ(given.motion.odometry_scale, 1.02);
  EXPECT_FALSE(given.motion.odometry_noise_known());  // The file had no noise.
  WriteText(dir / "odometry.yaml", "format: twintag-odometry\nversion: 1\ndistance_scale: 7\n");
  AmclParams bad;
  EXPECT_EQ(ApplyMapOdometryCalibration(map_yaml, &bad).rfind("ignored", 0), 0u);
  EXPECT_EQ(bad.motion.odometry_scale, 1.0);
  AmclParams far;
  far.motion.odometry_scale = 1.5;
  EXPECT_NE(far.Check().find("odometry_scale"), std::string::npos);
}

}  // namespace
}  // namespace twintag::localization
