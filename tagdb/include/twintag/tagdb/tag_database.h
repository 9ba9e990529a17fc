#pragma once
// The tag database (twintag-tagdb version 1): surveyed map_from_tag poses,
// their uncertainty, and the pairs usable for dual-tag start-up.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace twintag::tagdb {

inline constexpr const char* kTagDatabaseFormat = "twintag-tagdb";
inline constexpr int kTagDatabaseVersion = 1;

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct TagRecord {
  int id = 0;
  double size_m = 0.16;
  Eigen::Isometry3d map_from_tag = Eigen::Isometry3d::Identity();
  // Row-major over (x, y, z, rx, ry, rz); rotation as a small rotation
  // vector applied on the left of map_from_tag.
  std::optional<Matrix6d> covariance;
  std::optional<int> observations;
  std::optional<double> reprojection_rms_px;
};

struct TagDatabase {
  std::string family = "tag36h11";
  std::vector<TagRecord> tags;
  std::vector<std::pair<int, int>> pairs;

  const TagRecord* Find(int id) const;
};

// Throws InputError naming the file, line and key: unknown keys, duplicate
// ids, pairs naming unknown tags, non-positive sizes, bad covariances.
TagDatabase ReadTagDatabase(const std::string& path);
void WriteTagDatabase(const std::string& path, const TagDatabase& database);

// A user's pairs (format twintag-pairs, version 1, `pairs: [[a, b], ...]`),
// replacing the survey's discovered ones. Throws InputError naming the file,
// line and key; a pair naming a tag not in `database` is an error.
inline constexpr const char* kPairsFileFormat = "twintag-pairs";
inline constexpr int kPairsFileVersion = 1;
std::vector<std::pair<int, int>> ReadPairsFile(const std::string& path, const TagDatabase& database);

}  // namespace twintag::tagdb
