#include "twintag/sim/simulator.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/map_io.h"
#include "twintag/tagdb/tag_database.h"

namespace twintag::sim {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::TempDir;
using twintag::testing::WriteText;

const char* kTinyWorld = R"(format: twintag-world
version: 1
name: tiny
walls: [{points: [[-1, -3], [8, -3], [8, 3], [-1, 3]], closed: true, height: 3}]
boxes:
  - {name: panel, center: [7.5, 0], size: [0.4, 3], height: 2,
     tags: [{face: back, ids: [4, 5], offsets: [-0.3, 0.3], height: 0.6}]}
robot:
  start: [0, 0, 0]
  path:
    - {to: [3, 0], stop: 1}
    - {kidnap_to: [1, 1, 0], carried: 1}
    - [2, 1]
camera: {rate: 1}
)";

SimulateOptions Options(const TempDir& dir, const std::string& out, int seed) {
  SimulateOptions options;
  options.world_file = dir / "tiny.yaml";
  options.out_dir = dir / out;
  options.seed = seed;
  options.progress = false;
  return options;
}

TEST(Simulator, WritesAValidDatasetWithItsTruth) {
  TempDir dir;
  WriteText(dir / "tiny.yaml", kTinyWorld);
  const SimulationSummary summary = RunSimulation(Options(dir, "a", 5));
  const Dataset dataset = Dataset::Load(dir / "a");
  EXPECT_EQ(static_cast<int>(dataset.scans.size()), summary.scans);
  EXPECT_EQ(static_cast<int>(dataset.images.size()), summary.images);
  EXPECT_GT(summary.images, 3);
  ASSERT_TRUE(dataset.groundtruth.has_value());
  EXPECT_EQ(dataset.groundtruth->size(), dataset.odometry.size());
  const tagdb::TagDatabase tags = tagdb::ReadTagDatabase(dir / "a/truth/tags.yaml");
  ASSERT_EQ(tags.tags.size(), 2u);
  ASSERT_EQ(tags.pairs.size(), 1u);
  const mapping::OccupancyGrid map = mapping::ReadMap(dir / "a/truth/map.yaml");
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  const std::string kidnaps = ReadText(dir / "a/truth/kidnaps.csv");
  EXPECT_EQ(std::count(kidnaps.begin(), kidnaps.end(), '\n'), 2);  // Header + one kidnap.
  EXPECT_GT(summary.tag_sightings, 0);
}

TEST(Simulator, SameSeedSameDataDifferentSeedDifferentNoise) {
  TempDir dir;
  WriteText(dir / "tiny.yaml", kTinyWorld);
  RunSimulation(Options(dir, "a", 5));
  RunSimulation(Options(dir, "b", 5));
  RunSimulation(Options(dir, "c", 6));
  for (const std::string file : {"odom.csv", "scans.csv", "images/000002.png"}) {
    EXPECT_EQ(ReadText(dir / ("a/" + file)), ReadText(dir / ("b/" + file))) << file;
    EXPECT_NE(ReadText(dir / ("a/" + file)), ReadText(dir / ("c/" + file))) << file;
  }
  EXPECT_EQ(ReadText(dir / "a/groundtruth.tum"), ReadText(dir / "c/groundtruth.tum"));
}

TEST(Simulator, ImagesDoNotDependOnTheThreadCount) {
  TempDir dir;
  WriteText(dir / "tiny.yaml", kTinyWorld);
  SimulateOptions one = Options(dir, "one", 5), two = Options(dir, "two", 5);
  one.threads = 1;
  two.threads = 2;
  const int images = RunSimulation(one).images;
  RunSimulation(two);
  for (int k = 0; k < images; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "images/%06d.png", k);
    EXPECT_EQ(ReadText(dir / ("one/" + std::string(name))), ReadText(dir / ("two/" + std::string(name))))
        << name;
  }
}

TEST(Simulator, BadWorldLeavesNoOutput) {
  TempDir dir;
  std::string world = kTinyWorld;
  world.replace(world.find("[2, 1]"), 6, "[7.5, 0]");  // Into the panel.
  WriteText(dir / "tiny.yaml", world);
  EXPECT_THROW(RunSimulation(Options(dir, "out", 1)), InputError);
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "tiny.yaml") << "left behind: " << entry.path();
  }
}

TEST(Simulator, WorldTooLargeToRasteriseFailsBeforeSimulating) {
  TempDir dir;
  WriteText(dir / "huge.yaml",
            "format: twintag-world\nversion: 1\nname: huge\n"
            "walls: [{points: [[0, 0], [100000, 0], [100000, 100000]], height: 3}]\n"
            "robot: {start: [5, 5, 0], path: [[6, 5]]}\n");
  SimulateOptions options;
  options.world_file = dir / "huge.yaml";
  options.out_dir = dir / "out";
  options.progress = false;
  EXPECT_THROW(RunSimulation(options), InputError);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Simulator, RefusesToOverwriteWithoutPermission) {
  TempDir dir;
  WriteText(dir / "tiny.yaml", kTinyWorld);
  fs::create_directories(dir / "out");
  WriteText(dir / "out/keep.txt", "mine");
  EXPECT_THROW(RunSimulation(Options(dir, "out", 1)), InputError);
  EXPECT_EQ(ReadText(dir / "out/keep.txt"), "mine");
}

}  // namespace
}  // namespace twintag::sim
