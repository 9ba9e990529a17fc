// The only place that includes OctoMap (and OpenCV for the preview).
#include "twintag/mapping/map_export.h"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"
#include "twintag/mapping/map_io.h"
#include "twintag/mapping/occupancy_integration.h"

namespace twintag::mapping {

namespace fs = std::filesystem;

std::string MapExportOptions::Check() const { return occupancy.Check(); }

namespace {

void WritePreview(const std::string& path, const OccupancyGrid& grid, const MapBuildResult& result,
                  bool draw_closures) {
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
    if (lc.rejected || !draw_closures) continue;
    cv::line(image, to_pixel(result.trajectory[lc.anchor_node].pose),
             to_pixel(result.trajectory[lc.node].pose), cv::Scalar(60, 60, 230), 1, cv::LINE_AA);
  }
  for (size_t i = 1; i < result.trajectory.size(); ++i) {
    if (result.piece_of_scan[i] != result.piece_of_scan[i - 1]) continue;  // A break, not a drive.
    cv::line(image, to_pixel(result.trajectory[i - 1].pose), to_pixel(result.trajectory[i].pose),
             cv::Scalar(220, 120, 30), std::max(1, scale / 2), cv::LINE_AA);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw JobError("cannot encode " + path);
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  });
}

const char* StatusName(TrajectoryPiece::Status status) {
  switch (status) {
    case TrajectoryPiece::Status::kMap:
      return "map";
    case TrajectoryPiece::Status::kJoined:
      return "joined";
    case TrajectoryPiece::Status::kApart:
      return "apart";
  }
  return "";
}

// One line a piece of the recording; the pieces kept apart also get their
// own trajectory (piece_N.tum, N from 1, in a frame of their own).
void WritePieces(const std::filesystem::path& dir, const Dataset& dataset, const MapBuildResult& result) {
  WriteFileAtomically((dir / "pieces.csv").string(), [&](std::ostream& out) {
    out << "piece,first_scan,last_scan,t_start,t_end,status,joined_at_scan,join_score,why\n";
    for (size_t p = 0; p < result.pieces.size(); ++p) {
      const TrajectoryPiece& piece = result.pieces[p];
      std::string why = piece.why;
      for (char& c : why) c = c == '"' ? '\'' : c;
      char line[160];
      std::snprintf(line, sizeof(line), "%zu,%d,%d,%.6f,%.6f,%s,%d,%.3f,", p + 1, piece.first_scan,
                    piece.last_scan, dataset.scans[piece.first_scan].t, dataset.scans[piece.last_scan].t,
                    StatusName(piece.status), piece.joined_at_scan, piece.join_score);
      out << line << '"' << why << "\"\n";
    }
  });
  for (size_t p = 0; p < result.pieces.size(); ++p) {
    if (result.pieces[p].status == TrajectoryPiece::Status::kApart)
      WriteTum((dir / ("piece_" + std::to_string(p + 1) + ".tum")).string(), result.pieces[p].trajectory);
  }
}

}  // namespace

MapExportSummary WriteMapFolder(const std::string& out_dir, const Dataset& dataset,
                                const MapBuildResult& result, const MapExportOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw InputError({"", 0, "map export"}, why);
  const auto start = std::chrono::steady_clock::now();
  MapExportSummary summary;
  const LaserSpec& laser = dataset.info.laser;
  const OccupancyGrid grid = IntegrateScans(result.trajectory, result.scans, laser.base_from_laser,
                                            options.occupancy, &summary.occupancy);
  summary.width = grid.width();
  summary.height = grid.height();

  // The OctoMap holds the same cells, one voxel thick at the laser height
  // (voxels centred on the scan plane): the two files never disagree.
  const double r = options.occupancy.resolution_m;
  const double slice_z = (std::floor(laser.height_m / r) + 0.5) * r;
  octomap::OcTree tree(r);
  const float occupied_log_odds = tree.getClampingThresMaxLog();
  const float free_log_odds = tree.getClampingThresMinLog();
  for (int row = 0; row < grid.height(); ++row) {
    for (int col = 0; col < grid.width(); ++col) {
      const int8_t v = grid.at(col, row);
      if (v == kUnknown) continue;
      const Eigen::Vector2d center = grid.CenterOf(col, row);
      tree.setNodeValue(octomap::point3d(static_cast<float>(center.x()), static_cast<float>(center.y()),
                                         static_cast<float>(slice_z)),
                        v == kOccupied ? occupied_log_odds : free_log_odds, /*lazy_eval=*/true);
    }
  }
  tree.updateInnerOccupancy();
  summary.octree_memory_mb = tree.memoryUsage() / 1e6;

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
  WritePreview((staging / "map.png").string(), grid, result, options.draw_closures);
  WriteOdometryCalibration(
      (staging / kOdometryCalibrationFile).string(),
      {result.summary.odometry_scale, result.summary.odometry_scale_travel_m, result.summary.odometry_noise});
  if (result.pieces.size() > 1) WritePieces(staging, dataset, result);
  out.Commit();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace twintag::mapping
