#include "twintag/tagdb/apriltag_ros_export.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::tagdb {

namespace {

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.9g", v);
  return buffer;
}

std::string TagsYaml(const TagDatabase& database, const std::vector<BundleMember>& layout,
                     const AprilTagRosExportOptions& options) {
  std::ostringstream out;
  out << "# apriltag_ros tag descriptions written by `twintag export apriltag-ros`.\n"
      << "# Bundle frame = the " << options.map_frame << " frame; poses are map_from_tag (x right, y up,\n"
      << "# z out of the printed face: apriltag_ros's and twintag's tag frame are the same).\n"
      << "standalone_tags:\n  [\n";
  for (const TagRecord& tag : database.tags) {
    out << "    {id: " << tag.id << ", size: " << Number(tag.size_m) << ", name: tag_" << tag.id << "_detected},\n";
  }
  out << "  ]\ntag_bundles:\n  [\n    {\n      name: '" << options.bundle_name << "',\n      layout:\n        [\n";
  for (const BundleMember& m : layout) {
    out << "          {id: " << m.id << ", size: " << Number(m.size) << ", x: " << Number(m.x)
        << ", y: " << Number(m.y) << ", z: " << Number(m.z) << ", qw: " << Number(m.qw) << ", qx: " << Number(m.qx)
        << ", qy: " << Number(m.qy) << ", qz: " << Number(m.qz) << "},\n";
  }
  out << "        ]\n    }\n  ]\n";
  return out.str();
}

std::string SettingsYaml(const TagDatabase& database, const AprilTagRosExportOptions& options) {
  std::ostringstream out;
  out << "# apriltag_ros detector settings written by `twintag export apriltag-ros`.\n"
      << "tag_family: '" << database.family << "'\n"
      << "tag_threads: " << options.threads << "\n"
      << "tag_decimate: " << Number(options.decimate) << "\n"
      << "tag_blur: 0.0\n"
      << "tag_refine_edges: 1\n"
      << "tag_debug: 0\n"
      << "max_hamming_dist: 2\n"
      << "publish_tf: true\n"
      << "transport_hint: 'raw'\n";
  return out.str();
}

std::string Launch(const std::vector<BundleMember>& layout, const AprilTagRosExportOptions& options) {
  std::ostringstream out;
  out << "<launch>\n  <!-- The surveyed tag frames, written by `twintag export apriltag-ros`. -->\n";
  for (const BundleMember& m : layout) {
    out << "  <node pkg=\"tf2_ros\" type=\"static_transform_publisher\" name=\"twintag_tag_" << m.id
        << "\" args=\"" << Number(m.x) << " " << Number(m.y) << " " << Number(m.z) << " " << Number(m.qx) << " "
        << Number(m.qy) << " " << Number(m.qz) << " " << Number(m.qw) << " " << options.map_frame << " tag_"
        << m.id << "\"/>\n";
  }
  out << "</launch>\n";
  return out.str();
}

}  // namespace

std::string AprilTagRosExportOptions::Check() const {
  if (bundle_name.empty()) return "the bundle name must not be empty";
  if (map_frame.empty()) return "the map frame must not be empty";
  if (threads < 1) return "threads must be >= 1";
  if (!(decimate >= 1.0)) return "decimate must be >= 1";
  return "";
}

std::vector<BundleMember> BundleLayout(const TagDatabase& database) {
  std::vector<BundleMember> layout;
  for (const TagRecord& tag : database.tags) {
    const Eigen::Quaterniond q(tag.map_from_tag.linear());
    const Eigen::Vector3d& t = tag.map_from_tag.translation();
    layout.push_back({tag.id, tag.size_m, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()});
  }
  return layout;
}

std::array<Eigen::Vector3d, 4> BundleCorners(const BundleMember& m) {
  Eigen::Isometry3d bundle_from_tag = Eigen::Isometry3d::Identity();
  bundle_from_tag.linear() = Eigen::Quaterniond(m.qw, m.qx, m.qy, m.qz).normalized().toRotationMatrix();
  bundle_from_tag.translation() = Eigen::Vector3d(m.x, m.y, m.z);
  const double s = m.size / 2.0;
  return {bundle_from_tag * Eigen::Vector3d(-s, -s, 0), bundle_from_tag * Eigen::Vector3d(s, -s, 0),
          bundle_from_tag * Eigen::Vector3d(s, s, 0), bundle_from_tag * Eigen::Vector3d(-s, s, 0)};
}

void ExportAprilTagRos(const TagDatabase& database, const std::string& out_dir,
                       const AprilTagRosExportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({}, why);
  if (database.tags.empty()) throw InputError({}, "the tag database has no tags");
  const std::vector<BundleMember> layout = BundleLayout(database);
  AtomicDirectory out(out_dir, options.overwrite);
  const std::string staging = out.staging_path();
  WriteStringAtomically(staging + "/tags.yaml", TagsYaml(database, layout, options));
  WriteStringAtomically(staging + "/settings.yaml", SettingsYaml(database, options));
  WriteStringAtomically(staging + "/tags.launch", Launch(layout, options));
  out.Commit();
}

}  // namespace twintag::tagdb
