#include "twintag/localization/amcl_params.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"

namespace twintag::localization {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

// A nav2 amcl.yaml as nav2's own examples write it.
const char* kNav2File = R"(amcl:
  ros__parameters:
    use_sim_time: True
    alpha1: 0.1
    alpha2: 0.15
    alpha3: 0.2
    alpha4: 0.25
    alpha5: 0.3
    base_frame_id: "base_footprint"
    beam_skip_distance: 0.5
    beam_skip_error_threshold: 0.9
    beam_skip_threshold: 0.3
    do_beamskip: false
    global_frame_id: "map"
    lambda_short: 0.1
    laser_likelihood_max_dist: 2.5
    laser_max_range: 20.0
    laser_min_range: -1.0
    laser_model_type: "likelihood_field"
    max_beams: 90
    max_particles: 3000
    min_particles: 400
    odom_frame_id: "odom"
    pf_err: 0.04
    pf_z: 0.99
    recovery_alpha_fast: 0.0
    recovery_alpha_slow: 0.0
    resample_interval: 2
    robot_model_type: "nav2_amcl::OmniMotionModel"
    save_pose_rate: 0.5
    sigma_hit: 0.15
    tf_broadcast: true
    transform_tolerance: 1.0
    update_min_a: 0.3
    update_min_d: 0.2
    z_hit: 0.6
    z_max: 0.05
    z_rand: 0.4
    z_short: 0.05
    scan_topic: scan
)";

TEST(AmclParams, ReadsANav2File) {
  TempDir dir;
  WriteText(dir / "amcl.yaml", kNav2File);
  const AmclParams p = ReadAmclParams(dir / "amcl.yaml");
  EXPECT_DOUBLE_EQ(p.motion.alpha1, 0.1);
  EXPECT_DOUBLE_EQ(p.motion.alpha5, 0.3);
  EXPECT_EQ(p.filter.max_particles, 3000);
  EXPECT_EQ(p.filter.min_particles, 400);
  EXPECT_EQ(p.sensor.max_beams, 90);
  EXPECT_EQ(p.filter.resample_interval, 2);
  EXPECT_EQ(p.motion.robot_model_type, RobotModelType::kOmni);
  EXPECT_TRUE(p.motion.robot_model_type_given);
  EXPECT_DOUBLE_EQ(p.recovery.recovery_alpha_fast, 0.0);
  EXPECT_DOUBLE_EQ(p.sensor.sigma_hit, 0.15);
  EXPECT_DOUBLE_EQ(p.sensor.laser_max_range, 20.0);
}

TEST(AmclParams, FlatFileWithOurKeys) {
  TempDir dir;
  WriteText(dir / "p.yaml", "min_particles: 100\ntwintag: {tag_init_particles: 200, gate_min_fit: 0.7}\n");
  const AmclParams p = ReadAmclParams(dir / "p.yaml");
  EXPECT_EQ(p.filter.min_particles, 100);
  EXPECT_EQ(p.tags.tag_init_particles, 200);
  EXPECT_DOUBLE_EQ(p.tags.gate_min_fit, 0.7);
  EXPECT_FALSE(p.motion.robot_model_type_given);
}

void ExpectError(const std::string& text, const std::string& fragment, int line) {
  TempDir dir;
  WriteText(dir / "p.yaml", text);
  try {
    ReadAmclParams(dir / "p.yaml");
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.location().line, line) << e.what();
    }
  }
}

TEST(AmclParams, RejectsBadFiles) {
  ExpectError("min_particles: 100\nmax_particle: 200\n", "max_particle", 2);  // Misspelled.
  ExpectError("amcl:\n  ros__parameters:\n    alpha1: 0.1\n    z_hitt: 0.5\n", "z_hitt", 4);
  ExpectError("laser_model_type: likelihood_field_prob\n", "laser_model_type", 0);
  ExpectError("robot_model_type: ackermann\n", "robot_model_type", 0);
  ExpectError("min_particles: 500\nmax_particles: 100\n", "max_particles", 0);
  ExpectError("alpha1: -0.1\n", "alpha1", 0);
  ExpectError("do_beamskip: true\n", "do_beamskip", 0);
  ExpectError("twintag: {gate_min_fit: 1.5}\n", "gate_min_fit", 0);
  ExpectError("twintag: {unknown_key: 1}\n", "unknown_key", 0);
  ExpectError("sigma_hit: .nan\n", "sigma_hit", 0);
}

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
  WriteText(dir / "amcl.yaml", "twintag: {odometry_along_sigma: 0.05}\n");
  AmclParams given = ReadAmclParams(dir / "amcl.yaml");
  EXPECT_NE(ApplyMapOdometryCalibration(map_yaml, &given).find("0.9900"), std::string::npos);
  EXPECT_EQ(given.motion.odometry_along_sigma, 0.05);
  EXPECT_EQ(given.motion.odometry_lateral_sigma, 0.0);
  WriteText(dir / "amcl.yaml", "twintag: {odometry_lateral_sigma: 0.01}\n");
  EXPECT_THROW(ReadAmclParams(dir / "amcl.yaml"), InputError);  // Along must be given with it.
  WriteText(dir / "amcl.yaml", "twintag: {odometry_scale_sigma: 0}\n");
  EXPECT_THROW(ReadAmclParams(dir / "amcl.yaml"), InputError);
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
  WriteText(dir / "amcl.yaml", "twintag: {odometry_scale: 1.02}\n");
  AmclParams given = ReadAmclParams(dir / "amcl.yaml");
  EXPECT_EQ(ApplyMapOdometryCalibration(map_yaml, &given), "");
  EXPECT_EQ(given.motion.odometry_scale, 1.02);
  EXPECT_FALSE(given.motion.odometry_noise_known());  // The file had no noise.
  WriteText(dir / "odometry.yaml", "format: twintag-odometry\nversion: 1\ndistance_scale: 7\n");
  AmclParams bad;
  EXPECT_EQ(ApplyMapOdometryCalibration(map_yaml, &bad).rfind("ignored", 0), 0u);
  EXPECT_EQ(bad.motion.odometry_scale, 1.0);
  WriteText(dir / "amcl.yaml", "twintag: {odometry_scale: 1.5}\n");
  EXPECT_THROW(ReadAmclParams(dir / "amcl.yaml"), InputError);
}

}  // namespace
}  // namespace twintag::localization
