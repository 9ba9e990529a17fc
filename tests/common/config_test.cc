#include "twintag/common/config.h"

#include <gtest/gtest.h>

namespace twintag {
namespace {

TEST(ConfigNode, ReadsTypedValues) {
  const ConfigNode root =
      ConfigNode::LoadString("a: 1.5\nb: 3\nc: text\nd: true\ne: [1, 2, 3]\n", "test.yaml");
  EXPECT_DOUBLE_EQ(root.GetDouble("a"), 1.5);
  EXPECT_EQ(root.GetInt("b"), 3);
  EXPECT_EQ(root.GetString("c"), "text");
  EXPECT_TRUE(root.GetBool("d"));
  EXPECT_EQ(root.GetDoubles("e", 3).size(), 3u);
  EXPECT_EQ(root.GetDouble("missing", 2.0), 2.0);
  EXPECT_NO_THROW(root.CheckAllKeysUsed());
}

TEST(ConfigNode, UnknownKeyNamesFileLineAndPath) {
  const ConfigNode root = ConfigNode::LoadString("laser:\n  beams: 3\n  bemas: 4\n", "dataset.yaml");
  const ConfigNode laser = root.Child("laser");
  laser.GetInt("beams");
  try {
    laser.CheckAllKeysUsed();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, "dataset.yaml");
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().field, "laser.bemas");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  }
}

TEST(ConfigNode, RejectsWrongTypesAndNonFiniteNumbers) {
  const ConfigNode root = ConfigNode::LoadString("a: abc\nb: .nan\nc: 1.5\nd: [1, 2]\ne: maybe\n", "x.yaml");
  EXPECT_THROW(root.GetDouble("a"), InputError);
  EXPECT_THROW(root.GetDouble("b"), InputError);
  EXPECT_THROW(root.GetInt("c"), InputError);
  EXPECT_THROW(root.GetDoubles("d", 3), InputError);
  EXPECT_THROW(root.GetBool("e"), InputError);
  EXPECT_THROW(root.GetDouble("absent"), InputError);
}

TEST(ConfigNode, SyntaxErrorsCarryTheLine) {
  try {
    ConfigNode::LoadString("a: 1\nb: [1, 2\n", "broken.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.location().file, "broken.yaml");
    EXPECT_GT(e.location().line, 0);
  }
}

TEST(ConfigNode, MergeReplacesLeavesAndKeepsSiblings) {
  const ConfigNode base = ConfigNode::LoadString("a: {x: 1, y: 2}\nb: [1, 2]\n", "base.yaml");
  const ConfigNode over = ConfigNode::LoadString("a: {y: 5}\nb: [7]\n", "over.yaml");
  const ConfigNode merged = ConfigNode::Merge(base, over);
  EXPECT_EQ(merged.Child("a").GetInt("x"), 1);
  EXPECT_EQ(merged.Child("a").GetInt("y"), 5);
  EXPECT_EQ(merged.GetDoubles("b").size(), 1u);
}

TEST(ConfigNode, MissingFileIsAnInputError) {
  EXPECT_THROW(ConfigNode::LoadFile("/nonexistent/twintag.yaml"), InputError);
}

}  // namespace
}  // namespace twintag
