#include "twintag/tagdb/tag_database.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"
#include "twintag/common/errors.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::tagdb {
namespace {

using twintag::testing::TempDir;
using twintag::testing::WriteText;

TagDatabase Example() {
  TagDatabase db;
  for (int id : {3, 4}) {
    TagRecord tag;
    tag.id = id;
    tag.size_m = 0.16;
    tag.map_from_tag.translation() = Eigen::Vector3d(id, 1.0, 0.6);
    tag.map_from_tag.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    db.tags.push_back(tag);
  }
  Matrix6d cov = Matrix6d::Identity() * 1e-6;
  cov(0, 1) = cov(1, 0) = 2e-7;
  db.tags[0].covariance = cov;
  db.tags[0].observations = 12;
  db.tags[0].reprojection_rms_px = 0.31;
  db.pairs.emplace_back(3, 4);
  return db;
}

TEST(TagDatabase, RoundTrip) {
  TempDir dir;
  WriteTagDatabase(dir / "tags.yaml", Example());
  const TagDatabase read = ReadTagDatabase(dir / "tags.yaml");
  ASSERT_EQ(read.tags.size(), 2u);
  const TagRecord* tag = read.Find(3);
  ASSERT_NE(tag, nullptr);
  EXPECT_TRUE(tag->map_from_tag.isApprox(Example().tags[0].map_from_tag, 1e-6));
  ASSERT_TRUE(tag->covariance.has_value());
  EXPECT_NEAR((*tag->covariance)(0, 1), 2e-7, 1e-12);
  EXPECT_EQ(tag->observations.value_or(0), 12);
  EXPECT_FALSE(read.Find(4)->covariance.has_value());
  ASSERT_EQ(read.pairs.size(), 1u);
  EXPECT_EQ(read.pairs[0], std::make_pair(3, 4));
  EXPECT_EQ(read.Find(99), nullptr);
}

TEST(TagDatabase, ErrorsNameLineAndKey) {
  TempDir dir;
  const std::string head = "format: twintag-tagdb\nversion: 1\nframe: map\nfamily: tag36h11\n";
  const std::string tag3 = "  - {id: 3, size: 0.16, position: [0, 0, 0], orientation: [0, 0, 0, 1]}\n";
  auto expect_error = [&](const std::string& text, const std::string& field, const std::string& words) {
    WriteText(dir / "db.yaml", text);
    try {
      ReadTagDatabase(dir / "db.yaml");
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.location().field, field) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_GT(e.location().line, 0) << e.what();
    }
  };
  expect_error(head + "tags:\n" + tag3 + tag3, "tags[1].id", "duplicate tag id 3");
  expect_error(head + "tags:\n" + tag3 + "pairs: [[3, 7]]\n", "pairs[0]", "unknown tag 7");
  expect_error(head + "tags:\n" + tag3 + "pairs: [[3, 3]]\n", "pairs[0]", "twice");
  expect_error(head + "tags:\n  - {id: 3, size: 0, position: [0, 0, 0], orientation: [0, 0, 0, 1]}\n",
               "tags[0].size", "positive");
  expect_error(head + "tags:\n  - {id: 3, size: 0.1, position: [0, 0, 0], orientation: [0, 0, 0, 0]}\n",
               "tags[0].orientation", "zero norm");
  expect_error(head + "tags:\n  - {id: 3, size: 0.1, positon: [0, 0, 0], orientation: [0, 0, 0, 1]}\n",
               "tags[0].position", "missing");
  expect_error(head +
                   "tags:\n  - {id: 3, size: 0.1, position: [0, 0, 0], orientation: [0, 0, 0, 1], "
                   "covariance: [1, 2]}\n",
               "tags[0].covariance", "36 numbers");
  expect_error("format: twintag-tagdb\nversion: 9\nframe: map\nfamily: tag36h11\ntags: []\n", "version",
               "unsupported version 9");
  expect_error(head + "tags: []\ncolour: red\n", "colour", "unknown key");
}

TEST(PairsFile, ReadsUserPairsAndNamesBadOnes) {
  TempDir dir;
  TagDatabase db;
  for (int id : {1, 2, 3, 4}) {
    TagRecord t;
    t.id = id;
    db.tags.push_back(t);
  }
  WriteText(dir / "p.yaml", "format: twintag-pairs\nversion: 1\npairs:\n  - [1, 2]\n  - [4, 3]\n");
  const auto pairs = ReadPairsFile(dir / "p.yaml", db);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1], std::make_pair(4, 3));
  const auto expect_error = [&](const std::string& text, const std::string& needle) {
    WriteText(dir / "bad.yaml", text);
    try {
      ReadPairsFile(dir / "bad.yaml", db);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error("format: twintag-pairs\nversion: 1\npairs:\n  - [1, 2]\n  - [1, 9]\n", "unknown tag 9");
  expect_error("format: twintag-pairs\nversion: 1\npairs:\n  - [1, 2]\n  - [1, 9]\n", ":5");
  expect_error("format: twintag-pairs\nversion: 2\npairs: []\n", "version");
  expect_error("format: twintag-tagdb\nversion: 1\npairs: []\n", "format");
  expect_error("format: twintag-pairs\nversion: 1\npairs: [[1, 2]]\nextra: 1\n", "extra");
  expect_error("format: twintag-pairs\nversion: 1\npairs: [[1, 2], [2, 1]]\n", "duplicate pair");
  expect_error("format: twintag-pairs\nversion: 1\npairs: [[1, 1.5]]\n", "integers");
}

TEST(TagFamily, BitmapHasTheBlackBorderAndWhiteRing) {
  const auto family = TagFamily::Create("tag36h11");
  EXPECT_EQ(family->width_at_border(), 8);
  EXPECT_EQ(family->total_width(), 10);
  EXPECT_EQ(family->num_codes(), 587);
  const std::vector<uint8_t> bitmap = family->Bitmap(0);
  ASSERT_EQ(bitmap.size(), 100u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(bitmap[i], 255);             // White ring, top row.
    EXPECT_EQ(bitmap[10 + 1 + i % 8], 0);  // Black border, second row.
  }
  EXPECT_THROW(family->Bitmap(587), std::out_of_range);
  EXPECT_THROW(TagFamily::Create("tag99h99"), std::invalid_argument);
}

TEST(TagFamily, CornersFollowTheDetectorOrder) {
  const auto corners = TagCornersInTag(0.2);
  EXPECT_EQ(corners[0], Eigen::Vector3d(-0.1, -0.1, 0.0));  // Left-bottom.
  EXPECT_EQ(corners[2], Eigen::Vector3d(0.1, 0.1, 0.0));    // Right-top.
}

}  // namespace
}  // namespace twintag::tagdb
