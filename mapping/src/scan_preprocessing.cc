#include "twintag/mapping/scan_preprocessing.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

namespace twintag::mapping {

std::string ScanFilterOptions::Check() const {
  if (!(min_range_m >= 0.0)) return "min_range must be >= 0";
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) return "max_range must exceed min_range";
  if (!(voxel_size_m >= 0.0) || !std::isfinite(voxel_size_m)) return "voxel_size must be >= 0";
  if (!(missing_data_ray_length_m >= 0.0) || !std::isfinite(missing_data_ray_length_m)) {
    return "missing_data_ray_length must be >= 0";
  }
  return "";
}

FilteredScan FilterScan(const Scan& scan, const LaserSpec& laser, const ScanFilterOptions& options) {
  FilteredScan out;
  out.t = scan.t;
  const double max_range = std::min(options.max_range_m, laser.range_max_m);
  const double min_range = std::max(options.min_range_m, laser.range_min_m);
  pcl::PointCloud<pcl::PointXYZ>::Ptr hits(new pcl::PointCloud<pcl::PointXYZ>);
  hits->reserve(scan.ranges_m.size());
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    const double bearing = laser.BearingOf(static_cast<int>(i));
    const Eigen::Vector2d direction_in_laser(std::cos(bearing), std::sin(bearing));
    if (std::isnan(r) || r < min_range) {
      ++out.invalid_beams;
      continue;
    }
    if (std::isinf(r) || r > max_range) {
      if (options.missing_data_ray_length_m > 0.0) {
        const Eigen::Vector2d end =
            laser.base_from_laser *
            (direction_in_laser * std::min(max_range, options.missing_data_ray_length_m));
        out.misses_in_base.push_back(end.cast<float>());
      }
      continue;
    }
    const Eigen::Vector2d point_in_base =
        laser.base_from_laser * (direction_in_laser * static_cast<double>(r));
    hits->push_back(
        pcl::PointXYZ(static_cast<float>(point_in_base.x()), static_cast<float>(point_in_base.y()), 0.f));
  }
  if (options.voxel_size_m > 0.0 && hits->size() > 1) {
    pcl::VoxelGrid<pcl::PointXYZ> voxel;
    voxel.setInputCloud(hits);
    const float leaf = static_cast<float>(options.voxel_size_m);
    voxel.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<pcl::PointXYZ> downsampled;
    voxel.filter(downsampled);
    *hits = downsampled;
  }
  out.hits_in_base.reserve(hits->size());
  for (const pcl::PointXYZ& p : *hits) out.hits_in_base.emplace_back(p.x, p.y);
  return out;
}

}  // namespace twintag::mapping
