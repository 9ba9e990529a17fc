#include "twintag/evaluation/tag_layout.h"

#include <gtest/gtest.h>

#include <cmath>

namespace twintag::evaluation {
namespace {

constexpr double kExactM = 1e-9;
constexpr double kExactDeg = 1e-6;

std::map<int, Eigen::Isometry3d> Layout() {
  std::map<int, Eigen::Isometry3d> layout;
  for (int id = 0; id < 9; ++id) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(0.1 * (id % 3), 0.1 * (id / 3), 0.0);
    layout[id] = p;
  }
  return layout;
}

tagdb::TagDatabase Placed(const std::map<int, Eigen::Isometry3d>& layout,
                          const Eigen::Isometry3d& map_from_layout) {
  tagdb::TagDatabase db;
  for (const auto& [id, pose] : layout) {
    tagdb::TagRecord t;
    t.id = id;
    t.map_from_tag = map_from_layout * pose;
    db.tags.push_back(t);
  }
  return db;
}

TEST(TagLayout, ARigidlyMovedLayoutScoresZero) {
  const auto layout = Layout();
  Eigen::Isometry3d map_from_layout = Eigen::Isometry3d::Identity();
  map_from_layout.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  map_from_layout.translation() = Eigen::Vector3d(4, -2, 1);
  const TagLayoutScore s = ScoreAgainstLayout(Placed(layout, map_from_layout), layout);
  ASSERT_EQ(s.status, TagLayoutStatus::kScored);
  EXPECT_EQ(s.matched, 9);
  EXPECT_LT(s.centre_rms_m, kExactM);
  EXPECT_LT(s.normal_max_deg, kExactDeg);
  EXPECT_NEAR(s.scale, 1.0, 1e-9);
  EXPECT_TRUE(s.map_from_layout.isApprox(map_from_layout, 1e-9));
}

TEST(TagLayout, ErrorsScaleAndTiltAreMeasured) {
  const auto layout = Layout();
  tagdb::TagDatabase db = Placed(layout, Eigen::Isometry3d::Identity());
  // One centre 3 mm out of the board; the others' sum keeps the fit near identity.
  db.tags[4].map_from_tag.translation().z() += 0.003;
  // Every tag tilted by 0.5 deg about x: the board normal is off by it.
  for (tagdb::TagRecord& t : db.tags)
    t.map_from_tag.linear() =
        Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  db.tags.push_back(tagdb::TagRecord{});  // A tag the layout does not have.
  db.tags.back().id = 99;
  const TagLayoutScore s = ScoreAgainstLayout(db, layout);
  ASSERT_EQ(s.status, TagLayoutStatus::kScored);
  EXPECT_EQ(s.worst_tag, 4);
  EXPECT_NEAR(s.centre_max_m, 0.003 * 8.0 / 9.0, 1e-4);
  EXPECT_NEAR(s.board_normal_deg, 0.5, 0.01);
  EXPECT_EQ(s.not_in_layout, std::vector<int>{99});
  // A layout surveyed 1% too large.
  tagdb::TagDatabase big = Placed(layout, Eigen::Isometry3d::Identity());
  for (tagdb::TagRecord& t : big.tags) t.map_from_tag.translation() *= 1.01;
  const TagLayoutScore scaled = ScoreAgainstLayout(big, layout);
  EXPECT_NEAR(scaled.scale, 1.01, 1e-9);
  EXPECT_LT(scaled.centre_rms_scaled_m, kExactM);
  EXPECT_GT(scaled.centre_rms_m, 0.0005);
}

TEST(TagLayout, TooFewTagsInCommonIsSaid) {
  const auto layout = Layout();
  tagdb::TagDatabase db = Placed(layout, Eigen::Isometry3d::Identity());
  db.tags.resize(2);
  const TagLayoutScore s = ScoreAgainstLayout(db, layout);
  EXPECT_EQ(s.status, TagLayoutStatus::kTooFewTags);
  EXPECT_EQ(s.matched, 2);
  EXPECT_EQ(s.missing.size(), 7u);
}

}  // namespace
}  // namespace twintag::evaluation
