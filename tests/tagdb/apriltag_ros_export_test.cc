#include "twintag/tagdb/apriltag_ros_export.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {
namespace {

using twintag::testing::ReadText;
using twintag::testing::TempDir;

// tags.yaml keeps 9 significant digits: sub-micrometre on a factory map.
constexpr double kCornerToleranceM = 1e-6;

TagDatabase Tilted() {
  TagDatabase db;
  for (int id : {0, 1, 7, 12}) {
    TagRecord tag;
    tag.id = id;
    tag.size_m = id == 12 ? 0.2 : 0.16;
    tag.map_from_tag.translation() = Eigen::Vector3d(3.5 * id - 20.0, 8.1 + 0.25 * id, 0.6 + 0.1 * id);
    // Wall tags (face along a horizontal axis) at several headings, one on the floor, one tilted.
    tag.map_from_tag.linear() = (Eigen::AngleAxisd(0.7 * id - 1.0, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(id == 7 ? 0.0 : M_PI / 2 + 0.05 * id, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    db.tags.push_back(tag);
  }
  db.pairs = {{0, 1}};
  return db;
}

TEST(AprilTagRosExport, TheBundleLayoutReproducesTheDatabasesCorners) {
  TempDir dir;
  const TagDatabase db = Tilted();
  ExportAprilTagRos(db, dir / "out", AprilTagRosExportOptions());
  // Read back as apriltag_ros reads it (the YAML, not our structs).
  const YAML::Node tags = YAML::LoadFile(dir / "out/tags.yaml");
  ASSERT_EQ(tags["standalone_tags"].size(), db.tags.size());
  EXPECT_EQ(tags["standalone_tags"][2]["name"].as<std::string>(), "tag_7_detected");
  const YAML::Node bundle = tags["tag_bundles"][0];
  EXPECT_EQ(bundle["name"].as<std::string>(), "map_detected");
  ASSERT_EQ(bundle["layout"].size(), db.tags.size());
  double worst = 0.0;
  for (const YAML::Node& m : bundle["layout"]) {
    BundleMember member;
    member.id = m["id"].as<int>();
    member.size = m["size"].as<double>();
    member.x = m["x"].as<double>();
    member.y = m["y"].as<double>();
    member.z = m["z"].as<double>();
    member.qw = m["qw"].as<double>();
    member.qx = m["qx"].as<double>();
    member.qy = m["qy"].as<double>();
    member.qz = m["qz"].as<double>();
    const TagRecord* tag = db.Find(member.id);
    ASSERT_NE(tag, nullptr);
    const auto in_tag = TagCornersInTag(tag->size_m);
    const auto from_layout = BundleCorners(member);
    for (int k = 0; k < 4; ++k) {
      worst = std::max(worst, (tag->map_from_tag * in_tag[k] - from_layout[k]).norm());
    }
  }
  EXPECT_LT(worst, kCornerToleranceM);
}

TEST(AprilTagRosExport, SettingsAndStaticTransforms) {
  TempDir dir;
  AprilTagRosExportOptions options;
  options.decimate = 2.0;
  ExportAprilTagRos(Tilted(), dir / "out", options);
  const YAML::Node settings = YAML::LoadFile(dir / "out/settings.yaml");
  EXPECT_EQ(settings["tag_family"].as<std::string>(), "tag36h11");
  EXPECT_EQ(settings["tag_decimate"].as<double>(), 2.0);
  const std::string launch = ReadText(dir / "out/tags.launch");
  EXPECT_NE(launch.find("type=\"static_transform_publisher\""), std::string::npos);
  EXPECT_NE(launch.find(" map tag_12\""), std::string::npos) << launch;
  // static_transform_publisher takes x y z qx qy qz qw: tag 7 lies flat (identity tilt).
  const BundleMember seven = BundleLayout(Tilted())[2];
  std::ostringstream args;
  args.precision(9);
  args << seven.x << " " << seven.y << " " << seven.z << " " << seven.qx << " " << seven.qy << " " << seven.qz
       << " " << seven.qw << " map tag_7";
  EXPECT_NE(launch.find(args.str()), std::string::npos) << args.str() << "\n" << launch;
}

TEST(AprilTagRosExport, RefusesAnEmptyDatabaseAndAnExistingFolder) {
  TempDir dir;
  EXPECT_THROW(ExportAprilTagRos(TagDatabase(), dir / "a", AprilTagRosExportOptions()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
  ExportAprilTagRos(Tilted(), dir / "b", AprilTagRosExportOptions());
  EXPECT_ANY_THROW(ExportAprilTagRos(Tilted(), dir / "b", AprilTagRosExportOptions()));
  AprilTagRosExportOptions replace;
  replace.overwrite = true;
  ExportAprilTagRos(Tilted(), dir / "b", replace);
  AprilTagRosExportOptions bad;
  bad.decimate = 0.5;
  EXPECT_NE(bad.Check(), "");
}

}  // namespace
}  // namespace twintag::tagdb
