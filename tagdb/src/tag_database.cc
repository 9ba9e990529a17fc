#include "twintag/tagdb/tag_database.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/config.h"
#include "twintag/common/pose2.h"

namespace twintag::tagdb {

const TagRecord* TagDatabase::Find(int id) const {
  for (const TagRecord& tag : tags) {
    if (tag.id == id) return &tag;
  }
  return nullptr;
}

namespace {

TagRecord ReadTag(const ConfigNode& node) {
  TagRecord tag;
  tag.id = node.GetInt("id");
  if (tag.id < 0) node.Fail("id", "must be >= 0");
  tag.size_m = node.GetDouble("size");
  if (!(tag.size_m > 0.0)) node.Fail("size", "must be positive");
  const std::vector<double> p = node.GetDoubles("position", 3);
  const std::vector<double> q = node.GetDoubles("orientation", 4);
  try {
    tag.map_from_tag = IsometryFromTranslationQuaternion({p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]});
  } catch (const std::invalid_argument&) {
    node.Fail("orientation", "quaternion has zero norm");
  }
  if (node.Has("covariance")) {
    const std::vector<double> c = node.GetDoubles("covariance", 36);
    Matrix6d cov;
    for (int i = 0; i < 36; ++i) cov(i / 6, i % 6) = c[i];
    const double scale = std::max(1e-12, cov.cwiseAbs().maxCoeff());
    if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale) {
      node.Fail("covariance", "must be symmetric");
    }
    for (int i = 0; i < 6; ++i) {
      if (cov(i, i) < 0.0) node.Fail("covariance", "diagonal entries must be >= 0");
    }
    tag.covariance = cov;
  }
  if (node.Has("observations")) {
    tag.observations = node.GetInt("observations");
    if (*tag.observations < 0) node.Fail("observations", "must be >= 0");
  }
  if (node.Has("reprojection_rms_px")) {
    tag.reprojection_rms_px = node.GetDouble("reprojection_rms_px");
    if (*tag.reprojection_rms_px < 0.0) node.Fail("reprojection_rms_px", "must be >= 0");
  }
  node.CheckAllKeysUsed();
  return tag;
}

}  // namespace

namespace {

// `pairs: [[a, b], ...]` naming tags of `ids`, each pair once.
std::vector<std::pair<int, int>> ReadPairList(const ConfigNode& root, const std::set<int>& ids) {
  std::vector<std::pair<int, int>> pairs;
  std::set<std::pair<int, int>> seen;
  for (const ConfigNode& node : root.Sequence("pairs")) {
    if (!node.IsSequence()) node.Fail("", "expected [id_a, id_b]");
    const std::vector<double> ab = node.AsDoubles(2);
    if (!(std::abs(ab[0]) < 1e9 && std::abs(ab[1]) < 1e9)) node.Fail("", "tag ids out of range");
    const int a = static_cast<int>(ab[0]), b = static_cast<int>(ab[1]);
    if (a != ab[0] || b != ab[1]) node.Fail("", "tag ids must be integers");
    if (!ids.count(a)) node.Fail("", "pair names unknown tag " + std::to_string(a));
    if (!ids.count(b)) node.Fail("", "pair names unknown tag " + std::to_string(b));
    if (a == b) node.Fail("", "pair names tag " + std::to_string(a) + " twice");
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second) node.Fail("", "duplicate pair");
    pairs.emplace_back(a, b);
  }
  return pairs;
}

}  // namespace

std::vector<std::pair<int, int>> ReadPairsFile(const std::string& path, const TagDatabase& database) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  if (!root.IsMap()) root.Fail("", "expected a mapping with format, version and pairs");
  if (root.GetString("format") != kPairsFileFormat) {
    root.Fail("format", std::string("expected '") + kPairsFileFormat + "'");
  }
  if (root.GetInt("version") != kPairsFileVersion) {
    root.Fail("version", "unsupported version (this build reads " + std::to_string(kPairsFileVersion) + ")");
  }
  std::set<int> ids;
  for (const TagRecord& t : database.tags) ids.insert(t.id);
  std::vector<std::pair<int, int>> pairs = ReadPairList(root, ids);
  root.CheckAllKeysUsed();
  return pairs;
}

TagDatabase ReadTagDatabase(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  const std::string format = root.GetString("format");
  if (format != kTagDatabaseFormat) root.Fail("format", "expected 'twintag-tagdb', got '" + format + "'");
  const int version = root.GetInt("version");
  if (version != kTagDatabaseVersion) {
    root.Fail("version", "unsupported version " + std::to_string(version) + " (this build reads version 1)");
  }
  const std::string frame = root.GetString("frame");
  if (frame != "map") root.Fail("frame", "expected 'map', got '" + frame + "'");
  TagDatabase db;
  db.family = root.GetString("family");
  std::set<int> ids;
  for (const ConfigNode& node : root.Sequence("tags")) {
    if (!node.IsMap()) node.Fail("", "expected a mapping with id, size, position, orientation");
    TagRecord tag = ReadTag(node);
    if (!ids.insert(tag.id).second) node.Fail("id", "duplicate tag id " + std::to_string(tag.id));
    db.tags.push_back(std::move(tag));
  }
  if (root.Has("pairs")) db.pairs = ReadPairList(root, ids);
  root.CheckAllKeysUsed();
  return db;
}

void WriteTagDatabase(const std::string& path, const TagDatabase& db) {
  std::ostringstream out;
  char buffer[128];
  out << "format: " << kTagDatabaseFormat << "\n"
      << "version: " << kTagDatabaseVersion << "\n"
      << "frame: map\n"
      << "family: " << db.family << "\n"
      << "tags:\n";
  if (db.tags.empty()) out << "  []\n";
  for (const TagRecord& tag : db.tags) {
    const Eigen::Vector3d p = tag.map_from_tag.translation();
    const Eigen::Quaterniond q(tag.map_from_tag.linear());
    out << "  - id: " << tag.id << "\n";
    std::snprintf(buffer, sizeof(buffer), "    size: %.6g\n", tag.size_m);
    out << buffer;
    std::snprintf(buffer, sizeof(buffer), "    position: [%.6f, %.6f, %.6f]\n", p.x(), p.y(), p.z());
    out << buffer;
    std::snprintf(buffer, sizeof(buffer), "    orientation: [%.9f, %.9f, %.9f, %.9f]\n", q.x(), q.y(), q.z(),
                  q.w());
    out << buffer;
    if (tag.covariance) {
      out << "    covariance: [";
      for (int i = 0; i < 36; ++i) {
        std::snprintf(buffer, sizeof(buffer), "%s%.6e", i ? ", " : "", (*tag.covariance)(i / 6, i % 6));
        out << buffer;
      }
      out << "]\n";
    }
    if (tag.observations) out << "    observations: " << *tag.observations << "\n";
    if (tag.reprojection_rms_px) {
      std::snprintf(buffer, sizeof(buffer), "    reprojection_rms_px: %.4f\n", *tag.reprojection_rms_px);
      out << buffer;
    }
  }
  out << "pairs:";
  if (db.pairs.empty()) out << " []";
  out << "\n";
  for (const auto& [a, b] : db.pairs) out << "  - [" << a << ", " << b << "]\n";
  WriteStringAtomically(path, out.str());
}

}  // namespace twintag::tagdb
