#include "twintag/live/param_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/live/param_docs.h"
#include "twintag/live/param_readers.h"

namespace twintag::live {
namespace {

using localization::AmclParams;
using localization::RobotModelType;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

TEST(ParamsFile, ReadsANav2File) {
  TempDir dir;
  WriteText(dir / "amcl.yaml", kNav2File);
  const AmclParams p = ReadAmclParamsFile(dir / "amcl.yaml");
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

TEST(ParamsFile, FlatFileWithOurKeys) {
  TempDir dir;
  WriteText(dir / "p.yaml", "min_particles: 100\ntwintag: {tag_init_particles: 200, gate_min_fit: 0.7}\n");
  const AmclParams p = ReadAmclParamsFile(dir / "p.yaml");
  EXPECT_EQ(p.filter.min_particles, 100);
  EXPECT_EQ(p.tags.tag_init_particles, 200);
  EXPECT_DOUBLE_EQ(p.tags.gate_min_fit, 0.7);
  EXPECT_FALSE(p.motion.robot_model_type_given);
}

void ExpectError(const std::string& text, const std::string& fragment, int line) {
  TempDir dir;
  WriteText(dir / "p.yaml", text);
  try {
    ReadAmclParamsFile(dir / "p.yaml");
    FAIL() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.location().line, line) << e.what();
    }
  }
}

TEST(ParamsFile, RejectsBadFiles) {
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

// The committed defaults file and the reference page are the table written out.
TEST(ParamTable, CommittedFilesAreTheTable) {
  EXPECT_EQ(ReadAll(twintag::testing::SourceDir() + "/data/params/amcl.yaml"), Nav2ParamsYaml())
      << "run: twintag params --format yaml --out data/params/amcl.yaml";
  EXPECT_EQ(ReadAll(twintag::testing::SourceDir() + "/docs/parameters.md"), ParamsMarkdown())
      << "run: twintag params --format markdown --out docs/parameters.md";
}

// The defaults file reads back to the defaults, key for key.
TEST(ParamTable, DefaultsFileReadsBackToTheDefaults) {
  NodeParams read;
  const ParamsReport report =
      ReadParamsFile(twintag::testing::SourceDir() + "/data/params/amcl.yaml", "/amcl", &read);
  EXPECT_TRUE(report.ignored.empty());
  EXPECT_TRUE(report.node_keys.empty());  // They are written commented out.
  const NodeParams defaults;
  for (const ParamSpec& spec : NodeParamTable()) {
    if (spec.access.get == nullptr) continue;
    EXPECT_EQ(spec.access.get(read), spec.access.get(defaults)) << spec.name;
  }
}

TEST(ParamTable, NamesAreUniquePerFrontend) {
  std::set<std::string> nav2, ros1;
  for (const ParamSpec& spec : NodeParamTable()) {
    if (spec.frontends & kNav2Style) {
      EXPECT_TRUE(nav2.insert(spec.Nav2Key()).second) << spec.Nav2Key();
    }
    if (spec.frontends & kRos1) {
      EXPECT_TRUE(ros1.insert(spec.Ros1Key()).second) << spec.Ros1Key();
    }
    EXPECT_NE(spec.frontends, 0u) << spec.name;
    if (spec.section != ParamSection::kIgnored) {
      EXPECT_NE(spec.access.get, nullptr) << spec.name;
    }
  }
  EXPECT_GE(nav2.size(), 90u);
}

// Every settable key takes a value of its type through each reader and
// refuses one of another type, naming itself.
TEST(ParamTable, EveryKeyIsReadByEveryReader) {
  for (const ParamSpec& spec : NodeParamTable()) {
    if (spec.access.set == nullptr) continue;
    const ParamValue value = spec.access.get(NodeParams());
    NodeParams p;
    if (spec.frontends & kNav2Style) {
      EXPECT_NO_THROW(ApplyParamOverrides({{spec.Nav2Key(), ParamValueText(value)}}, &p)) << spec.name;
    }
    if (spec.frontends & kRos1) {
      EXPECT_NO_THROW(ApplyRos1Params({{spec.Ros1Key(), value}}, "/amcl/", &p)) << spec.name;
      const ParamValue wrong = spec.access.type == ParamType::kString ? ParamValue(1.5) : ParamValue("x");
      try {
        ApplyRos1Params({{spec.Ros1Key(), wrong}}, "/amcl/", &p);
        ADD_FAILURE() << spec.name << " took a value of another type";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/amcl/" + spec.Ros1Key()), std::string::npos) << e.what();
      }
    }
  }
}

// A key added to the table alone is read by every reader and written into
// both listings; without it, every reader refuses it by name.
TEST(ParamTable, AKeyAddedToTheTableOnlyReachesEveryReader) {
  ParamTable table = NodeParamTable();
  const ParamAccess seed_access = {
      ParamType::kInt, [](const NodeParams& p) -> ParamValue { return static_cast<int64_t>(p.seed); },
      [](const ParamValue& v, NodeParams* p) -> std::string {
        p->seed = static_cast<uint64_t>(std::get<int64_t>(v));
        return "";
      }};
  table.push_back({"test_only_key", ParamSection::kTwintag, "test_only_ros1", kBothFrontends, "", ">= 0",
                   "a key only this test declares", seed_access});
  TempDir dir;
  WriteText(dir / "p.yaml", "amcl:\n  ros__parameters:\n    twintag:\n      test_only_key: 7\n");
  NodeParams p;
  ReadParamsFile(dir / "p.yaml", "/amcl", &p, table);
  EXPECT_EQ(p.seed, 7u);
  ApplyParamOverrides({{"twintag.test_only_key", "8"}}, &p, table);
  EXPECT_EQ(p.seed, 8u);
  ApplyRos1Params({{"test_only_ros1", int64_t{9}}}, "/amcl/", &p, table);
  EXPECT_EQ(p.seed, 9u);
  EXPECT_NE(Nav2ParamsYaml(table).find("      test_only_key: 1  # a key only this test declares"),
            std::string::npos);
  EXPECT_NE(ParamsMarkdown(table).find("| `twintag.test_only_key` | `test_only_ros1` | int | 1 |"),
            std::string::npos);
  EXPECT_THROW(ReadParamsFile(dir / "p.yaml", "/amcl", &p), InputError);
  EXPECT_THROW(ApplyParamOverrides({{"twintag.test_only_key", "8"}}, &p), InputError);
  EXPECT_THROW(ApplyRos1Params({{"test_only_ros1", int64_t{9}}}, "/amcl/", &p), InputError);
}

TEST(Ros1Params, AmclNamesAndConversions) {
  NodeParams p;
  const ParamsReport report = ApplyRos1Params({{"kld_err", 0.02},
                                               {"odom_alpha3", int64_t{1}},
                                               {"odom_model_type", std::string("omni-corrected")},
                                               {"selective_resampling", false},
                                               {"save_pose_rate", 2.0},
                                               {"initial_pose_a", 7.0},
                                               {"gate_min_fit", 0.7},
                                               {"gui_publish_rate", std::string()},
                                               {"map_yaml", std::string("m.yaml")}},
                                              "/amcl/", &p);
  EXPECT_EQ(p.amcl.filter.pf_err, 0.02);
  EXPECT_EQ(p.amcl.motion.alpha3, 1.0);
  EXPECT_EQ(p.amcl.motion.robot_model_type, RobotModelType::kOmni);
  EXPECT_TRUE(p.amcl.motion.robot_model_type_given);
  EXPECT_EQ(p.amcl.filter.resample_ess_fraction, 1.0);
  EXPECT_EQ(p.live.pose_file_period_s, 0.5);
  ASSERT_TRUE(p.initial_pose.has_value());
  EXPECT_NEAR(p.initial_pose->yaw, 7.0 - 2.0 * M_PI, 1e-12);
  EXPECT_EQ(p.initial_pose->x, 0.0);
  EXPECT_EQ(p.amcl.tags.gate_min_fit, 0.7);
  EXPECT_EQ(p.map_yaml, "m.yaml");
  EXPECT_EQ(report.ignored, std::vector<std::string>{"gui_publish_rate"});
  // nav2's name is not ROS 1 amcl's.
  EXPECT_THROW(ApplyRos1Params({{"pf_err", 0.02}}, "/amcl/", &p), InputError);
  EXPECT_THROW(ApplyRos1Params({{"save_pose_rate", 0.0}}, "/amcl/", &p), InputError);
  EXPECT_THROW(ApplyRos1Params({{"min_particles", 1.5}}, "/amcl/", &p), InputError);
}

// ~params_file is read first; the ~ parameters override it.
TEST(Ros1Params, ParamsFileThenTheParameters) {
  TempDir dir;
  WriteText(dir / "amcl.yaml", "amcl:\n  ros__parameters:\n    max_beams: 90\n    min_particles: 300\n");
  NodeParams p;
  ApplyRos1Params({{"params_file", std::string(dir / "amcl.yaml")}, {"min_particles", int64_t{200}}},
                  "/amcl/", &p);
  EXPECT_EQ(p.amcl.sensor.max_beams, 90);
  EXPECT_EQ(p.amcl.filter.min_particles, 200);
}

TEST(Ros2Params, OverridesAreYamlScalars) {
  NodeParams p;
  ApplyParamOverrides({{"max_beams", "45"},
                       {"pf_err", "0.03"},
                       {"alpha1", "1"},
                       {"tf_broadcast", "false"},
                       {"global_frame_id", "1"},
                       {"twintag.lost_fit", "0.4"},
                       {"robot_model_type", "nav2_amcl::OmniMotionModel"}},
                      &p);
  EXPECT_EQ(p.amcl.sensor.max_beams, 45);
  EXPECT_EQ(p.amcl.filter.pf_err, 0.03);
  EXPECT_EQ(p.amcl.motion.alpha1, 1.0);
  EXPECT_FALSE(p.tf_broadcast);
  EXPECT_EQ(p.global_frame_id, "1");
  EXPECT_EQ(p.amcl.recovery.lost_fit, 0.4);
  EXPECT_EQ(p.amcl.motion.robot_model_type, RobotModelType::kOmni);
  for (const auto& [key, text] : std::vector<std::pair<std::string, std::string>>{{"max_beams", "4.5"},
                                                                                  {"pf_err", "x"},
                                                                                  {"tf_broadcast", "1"},
                                                                                  {"lost_fit", "0.4"},
                                                                                  {"pf_err", "nan"}}) {
    try {
      ApplyParamOverrides({{key, text}}, &p);
      ADD_FAILURE() << key << ":=" << text << " was taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("-p " + key), std::string::npos) << e.what();
    }
  }
}

TEST(Ros2Params, NodeNamesMatchAsRclDoes) {
  EXPECT_TRUE(NodeNameMatches("amcl", "/amcl"));
  EXPECT_TRUE(NodeNameMatches("amcl", "/robot1/amcl"));
  EXPECT_TRUE(NodeNameMatches("/amcl", "/amcl"));
  EXPECT_FALSE(NodeNameMatches("/amcl", "/robot1/amcl"));
  EXPECT_TRUE(NodeNameMatches("/**", "/robot1/amcl"));
  EXPECT_TRUE(NodeNameMatches("/**/amcl", "/a/b/amcl"));
  EXPECT_TRUE(NodeNameMatches("/robot1/*", "/robot1/amcl"));
  EXPECT_FALSE(NodeNameMatches("/robot2/*", "/robot1/amcl"));
  EXPECT_FALSE(NodeNameMatches("map_server", "/amcl"));
}

// A launch's shared file: other nodes' blocks are skipped, /** applies to all,
// the node's own block is read after it.
TEST(Ros2Params, SharedFileWithWildcards) {
  TempDir dir;
  WriteText(dir / "nav2.yaml",
            "/**:\n  ros__parameters:\n    global_frame_id: world\n"
            "map_server:\n  ros__parameters:\n    yaml_filename: map.yaml\n"
            "amcl:\n  ros__parameters:\n    max_beams: 30\n    twintag: {lost_fit: 0.45}\n"
            "    initial_pose: {x: 1.0, y: 2.0, z: 0.0, yaw: 0.5}\n");
  NodeParams p;
  const ParamsReport report = ReadParamsFile(dir / "nav2.yaml", "/amcl", &p);
  EXPECT_EQ(p.global_frame_id, "world");
  EXPECT_EQ(p.amcl.sensor.max_beams, 30);
  EXPECT_EQ(p.amcl.recovery.lost_fit, 0.45);
  EXPECT_EQ(report.ignored, std::vector<std::string>{"initial_pose"});
  EXPECT_EQ(report.node_keys, std::vector<std::string>{"global_frame_id"});
  NodeParams other;  // Only /** is for it.
  ReadParamsFile(dir / "nav2.yaml", "/controller_server", &other);
  EXPECT_EQ(other.global_frame_id, "world");
  EXPECT_EQ(other.amcl.sensor.max_beams, 60);
  WriteText(dir / "other.yaml", "map_server:\n  ros__parameters:\n    yaml_filename: map.yaml\n");
  EXPECT_THROW(ReadParamsFile(dir / "other.yaml", "/amcl", &other), InputError);
}

}  // namespace
}  // namespace twintag::live
