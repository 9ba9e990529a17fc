#include "twintag/mapping/scan_preprocessing.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace twintag::mapping {

std::string ScanFilterOptions::Check() const {
  if (!(min_range_m >= 0.0)) return "min_range must be >= 0";
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) return "max_range must exceed min_range";
  if (!(voxel_size_m >= 0.0) || !std::isfinite(voxel_size_m)) return "voxel_size must be >= 0";
  if (!(missing_data_ray_length_m >= 0.0) || !std::isfinite(missing_data_ray_length_m)) {
    return "missing_data_ray_length must be >= 0";
  }
  if (dropout_max_run_beams < 0) return "dropout_max_run_beams must be >= 0";
  if (!(dropout_margin_m >= 0.0) || !std::isfinite(dropout_margin_m)) return "dropout_margin must be >= 0";
  return "";
}

FilteredScan FilterScan(const Scan& scan, const LaserSpec& laser, const ScanFilterOptions& options) {
  FilteredScan out;
  out.t = scan.t;
  const double max_range = std::min(options.max_range_m, laser.range_max_m);
  const double min_range = std::max(options.min_range_m, laser.range_min_m);
  const int n = static_cast<int>(scan.ranges_m.size());
  enum class Beam : uint8_t { kReturn, kNoReturn, kInvalid };
  std::vector<Beam> kind(n);
  for (int i = 0; i < n; ++i) {
    const float r = scan.ranges_m[i];
    kind[i] = (std::isnan(r) || r < min_range)   ? Beam::kInvalid
              : (std::isinf(r) || r > max_range) ? Beam::kNoReturn
                                                 : Beam::kReturn;
  }
  // How far each no-return ray clears, run by run. A short run of dropouts
  // between two returns is a dark spot on the surface its neighbours hit:
  // it clears only up to the nearer of them. Invalid beams do not break a
  // run (nor beams a scan did not measure, on an interleaved grid).
  std::vector<double> clear_length(n, std::min(max_range, options.missing_data_ray_length_m));
  std::vector<int> measured;
  measured.reserve(n);
  for (int i = 0; i < n; ++i) {
    if (kind[i] != Beam::kInvalid) measured.push_back(i);
  }
  const int m = static_cast<int>(measured.size());
  for (int first = 0; first < m;) {
    if (kind[measured[first]] != Beam::kNoReturn) {
      ++first;
      continue;
    }
    int last = first;
    while (last + 1 < m && kind[measured[last + 1]] == Beam::kNoReturn) ++last;
    if (last - first + 1 <= options.dropout_max_run_beams && first > 0 && last + 1 < m) {
      const double flank = std::min(scan.ranges_m[measured[first - 1]], scan.ranges_m[measured[last + 1]]);
      for (int k = first; k <= last; ++k) {
        clear_length[measured[k]] = std::min(clear_length[measured[k]], flank - options.dropout_margin_m);
      }
    }
    first = last + 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr hits(new pcl::PointCloud<pcl::PointXYZ>);
  hits->reserve(scan.ranges_m.size());
  for (int i = 0; i < n; ++i) {
    const double bearing = laser.BearingOf(i);
    const Eigen::Vector2d direction_in_laser(std::cos(bearing), std::sin(bearing));
    if (kind[i] == Beam::kInvalid) {
      ++out.invalid_beams;
      continue;
    }
    if (kind[i] == Beam::kNoReturn) {
      if (clear_length[i] > 0.0) {
        out.misses_in_base.push_back(
            (laser.base_from_laser * (direction_in_laser * clear_length[i])).cast<float>());
      }
      continue;
    }
    const Eigen::Vector2d point_in_base =
        laser.base_from_laser * (direction_in_laser * static_cast<double>(scan.ranges_m[i]));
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
