// rosbag2's sqlite3 storage, Humble's schema 3 and Jazzy's 4: written, read
// back, and refused when it is not a bag.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/rosbag2/bag2.h"
#include "twintag/rosbag2/sqlite_bag.h"

namespace twintag::rosbag2 {
namespace {

using twintag::testing::TempDir;

TEST(Sqlite, BothSchemasReadBackInTimeOrder) {
  TempDir dir;
  for (int version : {3, 4}) {
    const std::string path = dir / ("bag_v" + std::to_string(version) + ".db3");
    {
      SqliteBagWriter writer(path, version, version == 3 ? "humble" : "jazzy");
      const int a = writer.AddTopic("/a", "std_msgs/msg/String", "- {}", "RIHS01_x", "string data\n");
      const int b = writer.AddTopic("/b", "std_msgs/msg/String", "- {}", "RIHS01_x", "string data\n");
      const uint8_t one[] = {1}, two[] = {2, 2};
      writer.Write(b, 300, two, 2);
      writer.Write(a, 100, one, 1);
      writer.Write(a, 200, two, 2);
      writer.Close(version == 3 ? 5 : 9, "rosbag2_bagfile_information: {}\n");
    }
    EXPECT_EQ(DetectStorageFormat(path), StorageFormat::kSqlite3);
    Bag2Reader reader(path);
    ASSERT_EQ(reader.topics().size(), 2u);
    EXPECT_EQ(reader.topics()[0].messages, 2);
    EXPECT_EQ(reader.topics()[0].type_hash, version == 4 ? "RIHS01_x" : "");
    std::vector<int64_t> times;
    reader.ForEach({}, [&](const Bag2Message& m) { times.push_back(m.log_time_ns); });
    EXPECT_EQ(times, (std::vector<int64_t>{100, 200, 300}));
    std::vector<int64_t> only_b;
    reader.ForEach({"/b"}, [&](const Bag2Message& m) { only_b.push_back(m.log_time_ns); });
    EXPECT_EQ(only_b, (std::vector<int64_t>{300}));
  }
}

TEST(Sqlite, ADatabaseWithoutMessagesIsNotABag) {
  TempDir dir;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "b.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, "
                         "serialization_format TEXT);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    Bag2Reader reader(dir / "b.db3");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'messages' table"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b.db3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twintag::rosbag2
