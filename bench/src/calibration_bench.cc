// Camera calibration on real aprilgrid frames: twintag's corners against
// OpenCV's aruco corners (DICT_APRILTAG_36h11 with the grid's 2-bit border),
// each calibrated by OpenCV's calibrateCamera (every corner) and by twintag's
// adjustment (outliers left out). Usage: calibration_bench GRID.yaml IMAGE...

#include <cstdio>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_views.h"
#include "twintag/calib/camera_calibration.h"

namespace {

using twintag::calib::BoardCorner;
using twintag::calib::BoardView;

double OpenCvRms(const std::vector<BoardView>& views, cv::Size size, double* fx) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const BoardView& v : views) {
    if (v.corners.size() < 16) continue;
    object.emplace_back();
    image.emplace_back();
    for (const BoardCorner& c : v.corners) {
      object.back().emplace_back(c.point_in_grid.x(), c.point_in_grid.y(), 0.0f);
      image.back().emplace_back(c.pixel.x(), c.pixel.y());
    }
  }
  cv::Mat k, d;
  std::vector<cv::Mat> r, t;
  const double rms = cv::calibrateCamera(object, image, size, k, d, r, t);
  *fx = k.at<double>(0, 0);
  return rms;
}

// aruco's corners (top-left, clockwise in the marker image) put in the
// detector's order (counter-clockwise) by the order that best matches
// twintag's corners of the same tags.
std::vector<BoardView> ArucoViews(const std::vector<std::string>& files,
                                  const twintag::calib::AprilGrid& grid,
                                  const std::vector<BoardView>& reference, int refinement, int* tags) {
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  parameters->markerBorderBits = 2;
  parameters->cornerRefinementMethod = refinement;
  std::vector<std::vector<std::vector<cv::Point2f>>> all_corners(files.size());
  std::vector<std::vector<int>> all_ids(files.size());
  // Eight candidate orders: four shifts, either direction.
  auto ours_index = [](int mapping, int a) {
    return mapping < 4 ? (a + mapping) % 4 : (mapping - a + 4) % 4;
  };
  std::vector<double> shift_cost(8, 0.0);
  for (size_t i = 0; i < files.size(); ++i) {
    const cv::Mat gray = cv::imread(files[i], cv::IMREAD_GRAYSCALE);
    cv::aruco::detectMarkers(gray, dictionary, all_corners[i], all_ids[i], parameters);
    std::map<std::pair<int, int>, Eigen::Vector2d> ours;
    for (const BoardCorner& c : reference[i].corners) ours[{c.tag_id, c.corner}] = c.pixel;
    for (size_t m = 0; m < all_ids[i].size(); ++m) {
      for (int shift = 0; shift < 8; ++shift) {
        for (int a = 0; a < 4; ++a) {
          const auto it = ours.find({all_ids[i][m], ours_index(shift, a)});
          if (it == ours.end()) continue;
          const cv::Point2f p = all_corners[i][m][a];
          shift_cost[shift] += std::min(100.0, (it->second - Eigen::Vector2d(p.x, p.y)).norm());
        }
      }
    }
  }
  const int shift =
      static_cast<int>(std::min_element(shift_cost.begin(), shift_cost.end()) - shift_cost.begin());
  std::vector<BoardView> views(files.size());
  *tags = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    views[i].file = files[i];
    views[i].width = reference[i].width;
    views[i].height = reference[i].height;
    for (size_t m = 0; m < all_ids[i].size(); ++m) {
      const int id = all_ids[i][m];
      if (!grid.HasTag(id)) continue;
      ++*tags;
      for (int a = 0; a < 4; ++a) {
        const int k = ours_index(shift, a);
        const cv::Point2f p = all_corners[i][m][a];
        views[i].corners.push_back({id, k, Eigen::Vector2d(p.x, p.y), grid.CornerInGrid(id, k)});
      }
    }
  }
  return views;
}

void Row(const char* name, int tags, const std::vector<BoardView>& views, cv::Size size) {
  double cv_fx = 0.0;
  const double cv_rms = OpenCvRms(views, size, &cv_fx);
  const twintag::calib::CameraCalibrationSummary s =
      twintag::calib::CalibrateCamera(views, twintag::calib::CameraCalibrationOptions{});
  std::printf("%-44s %6d %14.4f %10.2f %14.4f %7d %10.2f\n", name, tags, cv_rms, cv_fx, s.rms_px,
              s.views_used, s.camera.fx);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: calibration_bench GRID.yaml IMAGE...\n");
    return 2;
  }
  const twintag::calib::AprilGrid grid = twintag::calib::ReadAprilGrid(argv[1]);
  const std::vector<std::string> files(argv + 2, argv + argc);
  twintag::calib::BoardDetectionOptions options;
  const std::vector<BoardView> ours = twintag::calib::DetectBoardViews(files, grid, options);
  options.board.x_junctions = false;
  const std::vector<BoardView> edges = twintag::calib::DetectBoardViews(files, grid, options);
  options.board.completion.enabled = false;
  const std::vector<BoardView> library = twintag::calib::DetectBoardViews(files, grid, options);
  const cv::Size size(ours.front().width, ours.front().height);
  auto count = [](const std::vector<BoardView>& views) {
    int n = 0;
    for (const BoardView& v : views) n += v.tags_found;
    return n;
  };
  std::printf("%zu frames, %d tags on the grid each\n\n", files.size(), grid.num_tags());
  std::printf("%-44s %6s %14s %10s %14s %7s %10s\n", "corners", "tags", "OpenCV rms px", "OpenCV fx",
              "twintag rms px", "views", "twintag fx");
  for (const auto& [name, method] :
       {std::pair{"OpenCV aruco, no refinement", cv::aruco::CORNER_REFINE_NONE},
        std::pair{"OpenCV aruco, CORNER_REFINE_SUBPIX", cv::aruco::CORNER_REFINE_SUBPIX},
        std::pair{"OpenCV aruco, CORNER_REFINE_APRILTAG", cv::aruco::CORNER_REFINE_APRILTAG}}) {
    int tags = 0;
    const std::vector<BoardView> aruco = ArucoViews(files, grid, ours, method, &tags);
    Row(name, tags, aruco, size);
  }
  // Like with like: twintag's corners of exactly the corners aruco found.
  {
    int tags = 0;
    const std::vector<BoardView> aruco =
        ArucoViews(files, grid, ours, cv::aruco::CORNER_REFINE_SUBPIX, &tags);
    std::vector<BoardView> same = aruco, same_aruco = aruco;
    int shared_tags = 0;
    for (size_t i = 0; i < files.size(); ++i) {
      std::map<std::pair<int, int>, Eigen::Vector2d> mine;
      for (const BoardCorner& c : ours[i].corners) mine[{c.tag_id, c.corner}] = c.pixel;
      same[i].corners.clear();
      same_aruco[i].corners.clear();
      for (const BoardCorner& c : aruco[i].corners) {
        const auto it = mine.find({c.tag_id, c.corner});
        if (it == mine.end()) continue;
        same_aruco[i].corners.push_back(c);
        BoardCorner o = c;
        o.pixel = it->second;
        same[i].corners.push_back(o);
        shared_tags += c.corner == 0;
      }
    }
    Row("  the same corners: aruco SUBPIX", shared_tags, same_aruco, size);
    Row("  the same corners: twintag", shared_tags, same, size);
  }
  Row("twintag: library tags, edge/template corners", count(library), library, size);
  Row("twintag: + grid completion", count(edges), edges, size);
  Row("twintag: + X-junctions (default)", count(ours), ours, size);
  return 0;
}
