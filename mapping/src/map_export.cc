// The only place that includes OctoMap (and OpenCV for the preview).
#include "twintag/mapping/map_export.h"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/map_io.h"

namespace twintag::mapping {

namespace fs = std::filesystem;

std::string MapExportOptions::Check() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) return "resolution must be positive";
  if (!(max_range_m > 0.0)) return "max_range must be positive";
  if (!(insert_min_distance_m >= 0.0) || !(insert_min_angle_rad >= 0.0)) return "motion filter must be >= 0";
  return "";
}

namespace {

void WritePreview(const std::string& path, const OccupancyGrid& grid, const MapBuildResult& result) {
  cv::Mat image(grid.height(), grid.width(), CV_8UC3);
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      const int8_t v = grid.at(col, row);
      const uint8_t g = v < 0 ? 200 : (v > 50 ? 20 : 255);
      image.at<cv::Vec3b>(grid.height() - 1 - row, col) = cv::Vec3b(g, g, g);
    }
  }
  const int scale = std::max(1, std::min(4, 2000 / std::max(grid.width(), grid.height())));
  cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  auto to_pixel = [&](const Pose2& p) {
    const Eigen::Vector2d local = grid.origin().inverse() * p.translation();
    return cv::Point(static_cast<int>(local.x() / grid.resolution() * scale),
                     static_cast<int>((grid.height() - local.y() / grid.resolution()) * scale));
  };
  for (const LoopClosure& lc : result.loop_closures) {
    if (lc.rejected) continue;
    cv::line(image, to_pixel(result.trajectory[lc.anchor_node].pose),
             to_pixel(result.trajectory[lc.node].pose), cv::Scalar(60, 60, 230), 1, cv::LINE_AA);
  }
  for (size_t i = 1; i < result.trajectory.size(); ++i) {
    cv::line(image, to_pixel(result.trajectory[i - 1].pose), to_pixel(result.trajectory[i].pose),
             cv::Scalar(220, 120, 30), std::max(1, scale / 2), cv::LINE_AA);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw JobError("cannot encode " + path);
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace

MapExportSummary WriteMapFolder(const std::string& out_dir, const Dataset& dataset,
                                const MapBuildResult& result, const MapExportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map export"}, why);
  const auto start = std::chrono::steady_clock::now();
  MapExportSummary summary;
  const LaserSpec& laser = dataset.info.laser;
  const double z = laser.height_m;
  // Keep the slice's voxels centred on the laser plane.
  const double slice_z = (std::floor(z / options.resolution_m) + 0.5) * options.resolution_m;

  octomap::OcTree tree(options.resolution_m);
  Pose2 last_inserted;
  bool any = false;
  for (size_t i = 0; i < result.trajectory.size(); ++i) {
    const Pose2& map_from_base = result.trajectory[i].pose;
    const Pose2 since = last_inserted.inverse() * map_from_base;
    if (any && std::hypot(since.x, since.y) < options.insert_min_distance_m &&
        std::abs(since.yaw) < options.insert_min_angle_rad && i + 1 != result.trajectory.size()) {
      continue;
    }
    last_inserted = map_from_base;
    any = true;
    const FilteredScan& scan = result.scans[i];
    const Eigen::Vector2d sensor = map_from_base * laser.base_from_laser.translation();
    const octomap::point3d origin(static_cast<float>(sensor.x()), static_cast<float>(sensor.y()),
                                  static_cast<float>(slice_z));
    octomap::Pointcloud cloud;
    for (const auto& p : scan.hits_in_base) {
      const Eigen::Vector2d q = map_from_base * p.cast<double>();
      cloud.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(slice_z));
    }
    tree.insertPointCloud(cloud, origin, options.max_range_m, /*lazy_eval=*/true);
    // No-return beams: free space along them, no endpoint.
    for (const auto& p : scan.misses_in_base) {
      const Eigen::Vector2d q = map_from_base * p.cast<double>();
      tree.insertRay(
          origin,
          octomap::point3d(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(slice_z)),
          options.max_range_m, /*lazy_eval=*/true);
    }
    ++summary.scans_inserted;
  }
  tree.updateInnerOccupancy();
  summary.octree_memory_mb = tree.memoryUsage() / 1e6;

  // The 2D grid is the OctoMap's slice at the laser height.
  double min_x, min_y, min_z, max_x, max_y, max_z;
  tree.getMetricMin(min_x, min_y, min_z);
  tree.getMetricMax(max_x, max_y, max_z);
  const double r = options.resolution_m;
  const double origin_x = std::floor(min_x / r) * r, origin_y = std::floor(min_y / r) * r;
  const int width = std::max(1, static_cast<int>(std::ceil((max_x - origin_x) / r)));
  const int height = std::max(1, static_cast<int>(std::ceil((max_y - origin_y) / r)));
  OccupancyGrid grid(width, height, r, Pose2(origin_x, origin_y, 0.0));
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const octomap::OcTreeNode* node =
          tree.search(origin_x + (col + 0.5) * r, origin_y + (row + 0.5) * r, slice_z);
      if (!node) continue;
      const bool occupied = tree.isNodeOccupied(node);
      grid.set(col, row, occupied ? kOccupied : kFree);
      ++(occupied ? summary.occupied_cells : summary.free_cells);
    }
  }
  summary.width = width;
  summary.height = height;

  AtomicDirectory out(out_dir, options.overwrite);
  const fs::path staging(out.staging_path());
  WriteTum((staging / "trajectory.tum").string(), result.trajectory);
  WriteMap((staging / "map.yaml").string(), grid);
  {
    AtomicFile bt((staging / "map.bt").string(), std::ios::binary);
    // OctoMap chats on std::cerr while writing; keep the command's output clean.
    std::ostringstream chatter;
    std::streambuf* const cerr_buffer = std::cerr.rdbuf(chatter.rdbuf());
    const bool written = tree.writeBinary(bt.stream());
    std::cerr.rdbuf(cerr_buffer);
    if (!written) throw JobError("cannot write the OctoMap");
    bt.Commit();
  }
  WritePreview((staging / "map.png").string(), grid, result);
  out.Commit();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace twintag::mapping
