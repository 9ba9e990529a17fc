#include "twintag/common/csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/temp_dir.h"

namespace twintag {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

TEST(ParseDouble, AcceptsNumbersAndRejectsJunk) {
  double v = 0.0;
  EXPECT_TRUE(ParseDouble("1.25", &v));
  EXPECT_DOUBLE_EQ(v, 1.25);
  EXPECT_TRUE(ParseDouble("-3e2", &v));
  EXPECT_TRUE(ParseDouble("inf", &v));
  EXPECT_TRUE(std::isinf(v));
  EXPECT_TRUE(ParseDouble("nan", &v));
  EXPECT_FALSE(ParseDouble("", &v));
  EXPECT_FALSE(ParseDouble("1.0x", &v));
  EXPECT_FALSE(ParseDouble("0x10", &v));
  EXPECT_FALSE(ParseDouble("abc", &v));
  EXPECT_FALSE(ParseDouble("1e400", &v));  // Overflow is not inf.
  EXPECT_TRUE(ParseDouble("1e-400", &v));
}

TEST(CsvReader, ReportsLineAndColumnOfBadValues) {
  TempDir dir;
  WriteText(dir / "odom.csv", "t,x,y,yaw\n0,0,0,0\n0.1,0.2,zz,0\n");
  CsvReader reader(dir / "odom.csv", {"t", "x", "y", "yaw"});
  ASSERT_TRUE(reader.Next());
  EXPECT_DOUBLE_EQ(reader.Double(0), 0.0);
  ASSERT_TRUE(reader.Next());
  try {
    reader.Double(2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().field, "y");
  }
}

TEST(CsvReader, RejectsWrongHeaderAndColumnCount) {
  TempDir dir;
  WriteText(dir / "a.csv", "t,x,y\n");
  EXPECT_THROW(CsvReader(dir / "a.csv", {"t", "x", "y", "yaw"}), InputError);
  WriteText(dir / "b.csv", "t,x\n1,2,3\n");
  CsvReader reader(dir / "b.csv", {"t", "x"});
  EXPECT_THROW(reader.Next(), InputError);
  WriteText(dir / "empty.csv", "");
  EXPECT_THROW(CsvReader(dir / "empty.csv", {"t"}), InputError);
}

TEST(CsvReader, ToleratesCrlfAndBlankLines) {
  TempDir dir;
  WriteText(dir / "a.csv", "t,x\r\n1,2\r\n\r\n3,4\r\n");
  CsvReader reader(dir / "a.csv", {"t", "x"});
  int rows = 0;
  while (reader.Next()) ++rows;
  EXPECT_EQ(rows, 2);
}

}  // namespace
}  // namespace twintag
