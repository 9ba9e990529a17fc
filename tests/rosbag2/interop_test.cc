// twintag's ROS 2 bags against an independent implementation: Foxglove's
// TypeScript libraries (tools/ros2-interop/bagtool.mjs). Skips with a message
// without node or the tool's packages (scripts/install-deps.sh runs npm ci).
//  - The shared Freiburg ROS 1 bags, converted by the tool to MCAP (zstd,
//    lz4, none) and .db3, import to the same scans.csv, odom.csv and
//    dataset.yaml as the ROS 1 bag itself (when this build reads ROS 1).
//  - What twintag exports reads back with @mcap/core's indexed reader and
//    sql.js, decodes with @foxglove/rosmsg2-serialization to the values that
//    went in, and re-encodes to the same bytes.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "testing/round_trip.h"
#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag_io/bag_export.h"
#include "twintag/rosbag_io/bag_import.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ReadText;
using twintag::testing::RunCommand;
using twintag::testing::TempDir;

std::string ToolDir() { return twintag::testing::SourceDir() + "/tools/ros2-interop"; }

// Empty when the tool can run, else why not.
std::string ToolMissing() {
  if (RunCommand("node --version").exit_code != 0) return "node is not installed";
  if (!fs::exists(ToolDir() + "/node_modules/@mcap/core")) {
    return "the tool's packages are not installed (cd tools/ros2-interop && npm ci)";
  }
  return "";
}

twintag::testing::CommandResult Tool(const std::string& args) {
  return RunCommand("node '" + ToolDir() + "/bagtool.mjs' " + args);
}

RosbagImportSummary Import(const std::string& bag, const std::string& out) {
  RosbagImportOptions options;
  options.progress = false;
  options.name = "freiburg";  // dataset.yaml names the dataset: the same name for every storage.
  return ImportRosbag(bag, out, options);
}

class SharedBagsAsRos2 : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedBagsAsRos2, ImportLikeTheRos1Bag) {
  if (const std::string why = ToolMissing(); !why.empty()) GTEST_SKIP() << why;
  const std::string data = twintag::testing::SharedDataDir();
  const std::string bag = data + "/freiburg/bags/" + GetParam() + ".orig.bag";
  if (data.empty() || !fs::exists(bag)) GTEST_SKIP() << "the shared data (" << bag << ") is not here";
  TempDir dir;
  std::string reference;
  try {
    Import(bag, dir / "ros1");
    reference = dir / "ros1";
  } catch (const InputError& e) {
    if (std::string(e.what()).find("built without ROS 1") == std::string::npos) throw;
  }
  struct Variant {
    const char* storage;
    const char* compression;
    const char* distro;
  };
  std::string first;
  for (const Variant v : {Variant{"mcap", "zstd", "jazzy"}, Variant{"mcap", "lz4", "jazzy"},
                          Variant{"mcap", "none", "humble"}, Variant{"sqlite3", "none", "humble"}}) {
    const std::string name = std::string(v.storage) + "_" + v.compression;
    const auto converted = Tool("convert '" + bag + "' '" + (dir / name) + "' --storage " + v.storage +
                                " --compression " + v.compression + " --distro " + v.distro);
    ASSERT_EQ(converted.exit_code, 0) << converted.output;
    const RosbagImportSummary s = Import(dir / name, dir / ("out_" + name));
    EXPECT_NE(s.format.find(v.storage), std::string::npos) << s.format;
    const std::string out = dir / ("out_" + name);
    if (first.empty()) first = out;
    const std::string against = reference.empty() ? first : reference;
    for (const char* file : {"scans.csv", "odom.csv", "dataset.yaml"}) {
      EXPECT_EQ(ReadText(out + "/" + file), ReadText(against + "/" + file)) << name << ": " << file;
    }
  }
  if (reference.empty())
    GTEST_SKIP() << "this build reads no ROS 1 bags: the ROS 2 storages agreed with each other";
}

INSTANTIATE_TEST_SUITE_P(Freiburg, SharedBagsAsRos2, ::testing::Values("mit-csail", "aces"),
                         [](const auto& p) { return std::string(p.param) == "aces" ? "Aces" : "Csail"; });

std::string FloatHex(float v) {
  uint32_t bits = 0;
  std::memcpy(&bits, &v, 4);
  char out[9];
  std::snprintf(out, sizeof(out), "%08x", bits);
  return out;
}

TEST(TwintagBagsReadByFoxglove, EveryMessageDecodesToWhatWentIn) {
  if (const std::string why = ToolMissing(); !why.empty()) GTEST_SKIP() << why;
  TempDir dir;
  twintag::testing::SimulateRoundTripRecording(dir.path(), dir / "sim");
  const Dataset d = Dataset::Load(dir / "sim");
  struct Variant {
    BagFormat format;
    BagDistro distro;
    const char* name;
  };
  for (const Variant v : {Variant{BagFormat::kMcap, BagDistro::kJazzy, "mcap_jazzy"},
                          Variant{BagFormat::kMcap, BagDistro::kHumble, "mcap_humble"},
                          Variant{BagFormat::kSqlite3, BagDistro::kHumble, "db3_humble"},
                          Variant{BagFormat::kSqlite3, BagDistro::kJazzy, "db3_jazzy"}}) {
    RosbagExportOptions options;
    options.progress = false;
    options.format = v.format;
    options.distro = v.distro;
    ExportRosbag(dir / "sim", dir / v.name, options);
    const auto checked = Tool("check '" + (dir / v.name) + "' --json '" + (dir / v.name) +
                              ".json' --distro " + (v.distro == BagDistro::kHumble ? "humble" : "jazzy"));
    ASSERT_EQ(checked.exit_code, 0) << checked.output;
    const nlohmann::json j = nlohmann::json::parse(ReadText(dir / v.name + std::string(".json")));
    EXPECT_TRUE(j["reencoded_different"].empty()) << v.name << ": " << j["reencoded_different"].dump();
    EXPECT_EQ(j["topics"]["/scan"]["count"].get<size_t>(), d.scans.size()) << v.name;
    EXPECT_EQ(j["topics"]["/odom"]["count"].get<size_t>(), d.odometry.size()) << v.name;
    EXPECT_EQ(j["topics"]["/camera/image_raw"]["count"].get<size_t>(), d.images.size()) << v.name;
    if (v.format == BagFormat::kMcap) {
      EXPECT_EQ(j["topics"]["/tf_static"]["qos"].get<std::string>().find("durability: ") != std::string::npos,
                true);
      if (v.distro == BagDistro::kJazzy) {
        EXPECT_EQ(j["topics"]["/scan"]["hash"], *rosmsg::TypeHash("sensor_msgs/msg/LaserScan")) << v.name;
        // Iron and later keep metadata.yaml's content in the file ("rosbag2" record, without its top key).
        const std::string stored = j["mcap_metadata"]["rosbag2"]["serialized_metadata"].get<std::string>();
        EXPECT_EQ(stored.rfind("version: 9\nstorage_identifier: mcap\n", 0), 0u) << stored;
      } else {
        EXPECT_FALSE(j.contains("mcap_metadata")) << v.name;  // Humble's plugin writes none.
      }
    }
    // The first scan's ranges, bit for bit.
    const auto& ranges = j["first"]["/scan"]["ranges"];
    ASSERT_EQ(ranges.size(), d.scans.front().ranges_m.size());
    for (size_t i = 0; i < ranges.size(); ++i) {
      ASSERT_EQ(ranges[i].get<std::string>(), FloatHex(d.scans.front().ranges_m[i]))
          << v.name << " beam " << i;
    }
    // Every scan's ranges, bit for bit.
    ASSERT_EQ(j["scans"].size(), d.scans.size());
    for (size_t i = 0; i < d.scans.size(); ++i) {
      const std::vector<float>& r = d.scans[i].ranges_m;
      const std::string bytes(reinterpret_cast<const char*>(r.data()),
                              r.size() * sizeof(float));  // x86: little-endian.
      ASSERT_EQ(j["scans"][i]["ranges_sha256"].get<std::string>(), rosmsg::Sha256Hex(bytes))
          << v.name << " scan " << i;
    }
    // The mounts in /tf_static and the intrinsics.
    const auto& mounts = j["first"]["/tf_static"]["transforms"];
    ASSERT_EQ(mounts.size(), 2u);
    EXPECT_NEAR(mounts[0]["translation"]["x"].get<double>(), d.info.laser.base_from_laser.x, 1e-12);
    EXPECT_EQ(j["first"]["/camera/camera_info"]["k"][0].get<double>(), d.camera->fx);
    // Every image's pixels.
    ASSERT_EQ(j["images"].size(), d.images.size());
    for (size_t i = 0; i < d.images.size(); ++i) {
      const cv::Mat pixels = cv::imread(d.PathOf(d.images[i].file), cv::IMREAD_UNCHANGED);
      const std::string bytes(reinterpret_cast<const char*>(pixels.data), pixels.total() * pixels.elemSize());
      EXPECT_EQ(j["images"][i]["sha256"].get<std::string>(), rosmsg::Sha256Hex(bytes))
          << v.name << " image " << i;
      EXPECT_EQ(j["images"][i]["width"].get<int>(), pixels.cols);
    }
  }
}

}  // namespace
}  // namespace twintag::rosbag_io
