// `twintag export rosbag --format mcap|sqlite3` -> `twintag import rosbag`
// gives the dataset back, for every storage, compression and distro; split
// bags, lone files and bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "testing/round_trip.h"
#include "testing/temp_dir.h"
#include "twintag/common/dataset.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/bag2.h"
#include "twintag/rosbag2/mcap.h"
#include "twintag/rosbag_io/bag_export.h"
#include "twintag/rosbag_io/bag_import.h"
#include "twintag/rosmsg/cdr_messages.h"
#include "twintag/rosmsg/type_support.h"

namespace twintag::rosbag_io {
namespace {

namespace fs = std::filesystem;
using twintag::testing::ExpectSameDataset;
using twintag::testing::ReadText;
using twintag::testing::TempDir;

class Ros2RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    twintag::testing::SimulateRoundTripRecording(dir_->path(), *dir_ / "sim");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static RosbagImportSummary Import(const std::string& bag, const std::string& out) {
    RosbagImportOptions options;
    options.progress = false;
    return ImportRosbag(bag, out, options);
  }
  static RosbagExportSummary Export(const std::string& out, BagFormat format, BagDistro distro,
                                    std::optional<BagCompression> compression = std::nullopt,
                                    bool compressed_images = false) {
    RosbagExportOptions options;
    options.progress = false;
    options.format = format;
    options.distro = distro;
    options.compressed_images = compressed_images;
    if (compression) {
      options.compression = *compression;
      options.compression_given = true;
    }
    return ExportRosbag(*dir_ / "sim", out, options);
  }
  static TempDir* dir_;
};
TempDir* Ros2RoundTrip::dir_ = nullptr;

TEST_F(Ros2RoundTrip, McapEveryCompression) {
  for (auto [name, compression] :
       {std::pair{"zstd", BagCompression::kZstd}, std::pair{"lz4", BagCompression::kLz4},
        std::pair{"none", BagCompression::kNone}}) {
    const std::string bag = *dir_ / (std::string("mcap_") + name);
    const RosbagExportSummary s = Export(bag, BagFormat::kMcap, BagDistro::kJazzy, compression);
    EXPECT_TRUE(fs::exists(bag + "/metadata.yaml"));
    EXPECT_TRUE(fs::exists(bag + "/mcap_" + name + "_0.mcap")) << s.files[0];
    const RosbagImportSummary back = Import(bag, *dir_ / (std::string("back_") + name));
    EXPECT_EQ(back.format, "rosbag2 (mcap, 1 file)");
    EXPECT_EQ(back.groundtruth_topic, "/ground_truth");
    EXPECT_EQ(back.image_encoding, "mono8");
    ExpectSameDataset(*dir_ / "sim", *dir_ / (std::string("back_") + name));
  }
}

TEST_F(Ros2RoundTrip, SqliteHumbleAndJazzyAndCompressedImages) {
  Export(*dir_ / "humble", BagFormat::kSqlite3, BagDistro::kHumble);
  Export(*dir_ / "jazzy", BagFormat::kSqlite3, BagDistro::kJazzy, std::nullopt, /*compressed_images=*/true);
  Import(*dir_ / "humble", *dir_ / "back_humble");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "back_humble");
  const RosbagImportSummary jazzy =
      Import(*dir_ / "jazzy/jazzy_0.db3", *dir_ / "back_jazzy");  // A lone .db3.
  EXPECT_EQ(jazzy.image_topic, "/camera/image_raw/compressed");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "back_jazzy");
  const std::string humble_meta = ReadText(*dir_ / "humble/metadata.yaml");
  EXPECT_NE(humble_meta.find("version: 5"), std::string::npos);
  EXPECT_EQ(humble_meta.find("type_description_hash"), std::string::npos);  // Iron and later.
  const std::string jazzy_meta = ReadText(*dir_ / "jazzy/metadata.yaml");
  EXPECT_NE(jazzy_meta.find("version: 9"), std::string::npos);
  EXPECT_NE(jazzy_meta.find(*rosmsg::TypeHash("sensor_msgs/msg/LaserScan")), std::string::npos);
  EXPECT_NE(jazzy_meta.find("durability: transient_local"), std::string::npos);  // /tf_static
}

TEST_F(Ros2RoundTrip, SplitBagsAndFoldersWithoutMetadata) {
  Export(*dir_ / "split", BagFormat::kMcap, BagDistro::kJazzy);
  // Split the one file in two by topic halves: scans in file 1, the rest in file 0.
  rosbag2::McapReader reader(*dir_ / "split/split_0.mcap");
  const auto channels = reader.channels();
  const auto schemas = reader.schemas();
  rosbag2::McapWriterOptions options;
  options.compression = rosbag2::McapCompression::kLz4;
  {
    rosbag2::McapWriter first(*dir_ / "split/split_0.tmp", options),
        second(*dir_ / "split/split_1.mcap", options);
    std::map<uint16_t, uint16_t> s1, s2, c1, c2;
    for (const auto& [id, s] : schemas) {
      s1[id] = first.AddSchema(s.name, s.encoding, s.data);
      s2[id] = second.AddSchema(s.name, s.encoding, s.data);
    }
    for (const auto& [id, c] : channels) {
      c1[id] = first.AddChannel(s1[c.schema_id], c.topic, c.message_encoding, c.metadata);
      c2[id] = second.AddChannel(s2[c.schema_id], c.topic, c.message_encoding, c.metadata);
    }
    long n = 0, half = reader.message_counts().size();
    for (const auto& [id, count] : reader.message_counts()) n += count;
    half = n / 2;
    long i = 0;
    reader.ForEach([&](const rosbag2::McapMessage& m) {
      if (i++ < half) {
        first.Write(c1[m.channel_id], m.log_time, m.publish_time, m.data, m.size);
      } else {
        second.Write(c2[m.channel_id], m.log_time, m.publish_time, m.data, m.size);
      }
    });
    first.Close();
    second.Close();
  }
  fs::rename(*dir_ / "split/split_0.tmp", *dir_ / "split/split_0.mcap");
  // metadata.yaml still lists one file: rewrite it as rosbag2 would for a split bag.
  std::string meta = ReadText(*dir_ / "split/metadata.yaml");
  const std::string listed = "relative_file_paths:\n    - split_0.mcap";
  ASSERT_NE(meta.find(listed), std::string::npos) << meta;
  meta.replace(meta.find(listed), listed.size(), listed + "\n    - split_1.mcap");
  twintag::testing::WriteText(*dir_ / "split/metadata.yaml", meta);
  const RosbagImportSummary back = Import(*dir_ / "split", *dir_ / "back_split");
  EXPECT_EQ(back.format, "rosbag2 (mcap, 2 files)");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "back_split");
  // Without metadata.yaml the files are found by content, in name order.
  fs::remove(*dir_ / "split/metadata.yaml");
  Import(*dir_ / "split", *dir_ / "back_split_nometa");
  ExpectSameDataset(*dir_ / "sim", *dir_ / "back_split_nometa");
}

// A copy of an MCAP file with one extra topic of a type twintag does not
// read (/chatter, std_msgs/String), each message passed through `edit`.
void CopyMcapWithChatter(const std::string& from, const std::string& to,
                         const std::function<void(uint16_t channel, std::vector<uint8_t>*)>& edit) {
  rosbag2::McapReader reader(from);
  rosbag2::McapWriter out(to, {});
  std::map<uint16_t, uint16_t> schemas, channels;
  for (const auto& [id, s] : reader.schemas()) schemas[id] = out.AddSchema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : reader.channels()) {
    channels[id] = out.AddChannel(schemas[c.schema_id], c.topic, c.message_encoding, c.metadata);
  }
  const uint16_t other = out.AddSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  const uint16_t chatter = out.AddChannel(other, "/chatter", "cdr", {});
  const uint8_t hello[] = {0, 1, 0, 0, 6, 0, 0, 0, 'h', 'e', 'l', 'l', 'o', 0};
  out.Write(chatter, 1, 1, hello, sizeof(hello));
  reader.ForEach([&](const rosbag2::McapMessage& m) {
    std::vector<uint8_t> data(m.data, m.data + m.size);
    edit(m.channel_id, &data);
    out.Write(channels[m.channel_id], m.log_time, m.publish_time, data.data(), data.size());
  });
  out.Close();
}

std::string ImportError(const std::string& bag, const std::string& out) {
  try {
    RosbagImportOptions options;
    options.progress = false;
    ImportRosbag(bag, out, options);
  } catch (const InputError& e) {
    EXPECT_FALSE(fs::exists(out)) << "a refused import wrote " << out;
    return e.what();
  }
  return "";
}

TEST_F(Ros2RoundTrip, BadInputIsRefusedNamingTheFileTopicAndMessage) {
  Export(*dir_ / "bad", BagFormat::kMcap, BagDistro::kJazzy, BagCompression::kNone);
  // metadata.yaml that lists a file that is not there.
  fs::copy(*dir_ / "bad", *dir_ / "missing", fs::copy_options::recursive);
  fs::remove(*dir_ / "missing/bad_0.mcap");
  const std::string missing = ImportError(*dir_ / "missing", *dir_ / "out_missing");
  EXPECT_NE(missing.find("metadata.yaml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("bad_0.mcap"), std::string::npos) << missing;

  // A scan whose ranges' count lies: the file, the topic and the message are named.
  rosbag2::McapReader reader(*dir_ / "bad/bad_0.mcap");
  uint16_t scan_channel = 0;
  for (const auto& [id, c] : reader.channels()) {
    if (c.topic == "/scan") scan_channel = id;
  }
  long scans = 0;
  CopyMcapWithChatter(*dir_ / "bad/bad_0.mcap", *dir_ / "lie.mcap",
                      [&](uint16_t channel, std::vector<uint8_t>* data) {
                        if (channel != scan_channel || scans++ != 5) return;
                        const rosmsg::LaserScan scan = rosmsg::DecodeCdr<rosmsg::LaserScan>(*data);
                        const size_t count_at = 4 + 8 + 4 + scan.header.frame_id.size() + 1;
                        const size_t aligned = 4 + ((count_at - 4 + 3) / 4) * 4 + 7 * 4;
                        (*data)[aligned + 3] = 0x40;  // ranges: a count of 2^30 and some.
                      });
  const std::string lie = ImportError(*dir_ / "lie.mcap", *dir_ / "out_lie");
  EXPECT_NE(lie.find("lie.mcap"), std::string::npos) << lie;
  EXPECT_NE(lie.find("topic /scan, message 5"), std::string::npos) << lie;
  EXPECT_NE(lie.find("field ranges"), std::string::npos) << lie;

  // Not a bag at all.
  twintag::testing::WriteText(*dir_ / "notes.mcap", "these are notes, not a bag\n");
  EXPECT_NE(ImportError(*dir_ / "notes.mcap", *dir_ / "out_notes").find("not a bag"), std::string::npos);
}

TEST_F(Ros2RoundTrip, UnknownTypesAreSkippedAndListed) {
  Export(*dir_ / "plain", BagFormat::kMcap, BagDistro::kJazzy);
  CopyMcapWithChatter(*dir_ / "plain/plain_0.mcap", *dir_ / "extra.mcap",
                      [](uint16_t, std::vector<uint8_t>*) {});
  const RosbagImportSummary s = Import(*dir_ / "extra.mcap", *dir_ / "out_extra");
  bool listed = false;
  for (const BagTopic& t : s.topics) {
    if (t.topic == "/chatter") {
      listed = true;
      EXPECT_EQ(t.type, "std_msgs/msg/String");
      EXPECT_EQ(t.use, "skipped");
      EXPECT_EQ(t.messages, 1);
    }
  }
  EXPECT_TRUE(listed);
  ExpectSameDataset(*dir_ / "sim", *dir_ / "out_extra");
}

TEST_F(Ros2RoundTrip, TheCommandLineExitsTwoOnBadInputAndImportsARecordingCutShort) {
  const std::string twintag = "'" + twintag::testing::TwintagBinary() + "'";
  twintag::testing::WriteText(*dir_ / "notes.txt", "not a bag\n");
  const auto not_a_bag = twintag::testing::RunCommand(twintag + " import rosbag '" + (*dir_ / "notes.txt") +
                                                      "' --out '" + (*dir_ / "cli_notes") + "' --quiet");
  EXPECT_EQ(not_a_bag.exit_code, 2) << not_a_bag.output;
  EXPECT_NE(not_a_bag.output.find("notes.txt"), std::string::npos) << not_a_bag.output;
  EXPECT_FALSE(fs::exists(*dir_ / "cli_notes"));

  const auto wrong =
      twintag::testing::RunCommand(twintag + " export rosbag '" + (*dir_ / "sim") + "' --out '" +
                                   (*dir_ / "cli_db3") + "' --format sqlite3 --compression zstd --quiet");
  EXPECT_EQ(wrong.exit_code, 2) << wrong.output;
  EXPECT_NE(wrong.output.find("sqlite3 bag is not compressed"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(*dir_ / "cli_db3"));

  // A recording cut short by a crash: no summary, no footer, half a chunk.
  const auto exported =
      twintag::testing::RunCommand(twintag + " export rosbag '" + (*dir_ / "sim") + "' --out '" +
                                   (*dir_ / "cli_cut") + "' --format mcap --quiet");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  const std::string file = *dir_ / "cli_cut/cli_cut_0.mcap";
  fs::resize_file(file, fs::file_size(file) * 6 / 10);
  fs::remove(*dir_ / "cli_cut/metadata.yaml");  // A crash leaves none either.
  const auto cut = twintag::testing::RunCommand(twintag + " import rosbag '" + (*dir_ / "cli_cut") +
                                                "' --out '" + (*dir_ / "cli_cut_out") + "' --quiet");
  EXPECT_EQ(cut.exit_code, 0) << cut.output;
  EXPECT_NE(cut.output.find("warning: "), std::string::npos) << cut.output;
  EXPECT_NE(cut.output.find("bytes after byte"), std::string::npos) << cut.output;
  const Dataset whole = Dataset::Load(*dir_ / "sim"), part = Dataset::Load(*dir_ / "cli_cut_out");
  EXPECT_GT(part.scans.size(), whole.scans.size() / 3);
  EXPECT_LT(part.scans.size(), whole.scans.size());
}

}  // namespace
}  // namespace twintag::rosbag_io
