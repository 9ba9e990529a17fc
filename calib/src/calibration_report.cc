#include "twintag/calib/calibration_report.h"

#include <cstdio>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "twintag/common/atomic_output.h"
#include "twintag/common/errors.h"

namespace twintag::calib {

namespace {

Eigen::Vector2d ProjectCorner(const CameraModel& camera, const Eigen::Isometry3d& camera_from_grid,
                              const Eigen::Vector3d& point_in_grid) {
  const auto p = camera.Project(camera_from_grid * point_in_grid);
  return p ? *p : Eigen::Vector2d(1e9, 1e9);
}

}  // namespace

ViewCoverage CheckViewCoverage(const BoardView& view, const AprilGrid& grid, const CameraModel& camera,
                               const Eigen::Isometry3d& camera_from_grid, double margin_px) {
  ViewCoverage out;
  std::vector<bool> found(grid.num_tags(), false);
  for (const BoardCorner& c : view.corners) found[c.tag_id] = true;
  out.whole_board_in_view = true;
  for (int id = 0; id < grid.num_tags(); ++id) {
    bool inside = true;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = camera_from_grid * grid.CornerInGrid(id, k);
      const auto px = camera.Project(p);
      inside = inside && px && camera.Contains(*px, margin_px);
    }
    out.whole_board_in_view = out.whole_board_in_view && inside;
    if (!inside) continue;
    ++out.tags_in_view;
    if (!found[id]) out.missed_tags.push_back(id);
  }
  return out;
}

ViewCoverage CalibratedViewCoverage(const CameraCalibrationSummary& summary,
                                    const std::vector<BoardView>& views, const AprilGrid& grid, size_t v) {
  if (summary.status != CalibrationStatus::kConverged || summary.views[v].rejected) return ViewCoverage{};
  return CheckViewCoverage(views[v], grid, summary.camera, summary.views[v].camera_from_grid);
}

std::string TagIdList(const std::vector<int>& ids) {
  std::string out;
  for (int id : ids) out += (out.empty() ? "" : " ") + std::to_string(id);
  return out;
}

void WriteCoveragePicture(const std::string& png_path, const std::vector<BoardView>& views,
                          const CameraCalibrationSummary& summary) {
  const int width = summary.camera.width > 0 ? summary.camera.width : (views.empty() ? 640 : views[0].width);
  const int height =
      summary.camera.height > 0 ? summary.camera.height : (views.empty() ? 480 : views[0].height);
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t v = 0; v < views.size() && v < summary.views.size(); ++v) {
    for (const BoardCorner& c : views[v].corners) {
      const cv::Point at(cvRound(c.pixel.x()), cvRound(c.pixel.y()));
      if (summary.views[v].rejected || summary.status != CalibrationStatus::kConverged) {
        cv::drawMarker(canvas, at, cv::Scalar(140, 140, 140), cv::MARKER_CROSS, 5, 1);
        continue;
      }
      const double r =
          (ProjectCorner(summary.camera, summary.views[v].camera_from_grid, c.point_in_grid) - c.pixel)
              .norm();
      const cv::Scalar colour = r < 0.2   ? cv::Scalar(0, 200, 0)
                                : r < 0.5 ? cv::Scalar(0, 220, 255)
                                          : cv::Scalar(0, 0, 255);
      cv::circle(canvas, at, 2, colour, cv::FILLED, cv::LINE_AA);
    }
  }
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", canvas, png)) throw JobError("could not encode " + png_path);
  WriteStringAtomically(png_path, std::string(png.begin(), png.end()));
}

void WriteCalibrationReport(const std::string& dir, const std::vector<BoardView>& views,
                            const AprilGrid& grid, const CameraCalibrationSummary& summary) {
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir + "/views.csv", [&](std::ostream& out) {
    out << "file,tags,tags_in_view,missed_tags,corners,used,rms_px,max_px,rejected,why\n";
    char line[1024];
    for (size_t v = 0; v < summary.views.size() && v < views.size(); ++v) {
      const ViewResidual& r = summary.views[v];
      const ViewCoverage coverage = CalibratedViewCoverage(summary, views, grid, v);
      std::snprintf(line, sizeof(line), "%s,%d,%d,%s,%d,%d,%.4f,%.4f,%d,\"%s\"\n", r.file.c_str(),
                    views[v].tags_found, coverage.tags_in_view, TagIdList(coverage.missed_tags).c_str(),
                    r.corners, r.used, r.rms_px, r.max_px, r.rejected ? 1 : 0, r.why.c_str());
      out << line;
    }
  });
  WriteCoveragePicture(dir + "/coverage.png", views, summary);
}

}  // namespace twintag::calib
