#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_views.h"
#include "twintag/calib/calibration_report.h"
#include "twintag/calib/camera_calibration.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/camera_model.h"

namespace twintag::apps {

namespace {

void PrintCameraSummary(const calib::CameraCalibrationSummary& s,
                        const std::vector<calib::BoardView>& views) {
  std::printf("%-28s %5s %7s %5s %8s %8s  %s\n", "view", "tags", "corners", "used", "rms px", "max px", "");
  for (size_t v = 0; v < s.views.size(); ++v) {
    const calib::ViewResidual& r = s.views[v];
    const std::string name = std::filesystem::path(r.file).filename().string();
    std::printf("%-28s %5d %7d %5d %8.3f %8.3f  %s\n", name.c_str(), views[v].tags_found, r.corners, r.used,
                r.rms_px, r.max_px, r.rejected ? ("rejected: " + r.why).c_str() : "");
  }
  const CameraModel& c = s.camera;
  std::printf("\ncalibrate camera: %s, %d views, %d corners (%d outliers left out), rms %.4f px\n",
              calib::CalibrationStatusName(s.status), s.views_used, s.corners_used, s.outlier_corners,
              s.rms_px);
  std::printf("  fx %.3f +- %.3f  fy %.3f +- %.3f  cx %.3f +- %.3f  cy %.3f +- %.3f\n", c.fx, s.stddev[0],
              c.fy, s.stddev[1], c.cx, s.stddev[2], c.cy, s.stddev[3]);
  std::printf("  k1 %.5f  k2 %.5f  p1 %.6f  p2 %.6f  k3 %.5f\n", c.distortion[0], c.distortion[1],
              c.distortion[2], c.distortion[3], c.distortion[4]);
}

nlohmann::json CameraSummaryJson(const calib::CameraCalibrationSummary& s) {
  const CameraModel& c = s.camera;
  nlohmann::json j;
  j["status"] = calib::CalibrationStatusName(s.status);
  j["message"] = s.message;
  j["rms_px"] = s.rms_px;
  j["views_used"] = s.views_used;
  j["corners_used"] = s.corners_used;
  j["outlier_corners"] = s.outlier_corners;
  j["width"] = c.width;
  j["height"] = c.height;
  j["fx"] = c.fx;
  j["fy"] = c.fy;
  j["cx"] = c.cx;
  j["cy"] = c.cy;
  j["distortion"] = c.distortion;
  j["stddev"] = {{"fx", s.stddev[0]}, {"fy", s.stddev[1]}, {"cx", s.stddev[2]}, {"cy", s.stddev[3]}};
  nlohmann::json views = nlohmann::json::array();
  for (const calib::ViewResidual& r : s.views) {
    views.push_back({{"file", r.file},
                     {"corners", r.corners},
                     {"used", r.used},
                     {"rms_px", r.rms_px},
                     {"max_px", r.max_px},
                     {"rejected", r.rejected},
                     {"why", r.why}});
  }
  j["views"] = views;
  return j;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  CLI::App app{"Calibrate a camera from aprilgrid views, or its mounting on a tracked rig",
               "twintag calibrate"};
  app.require_subcommand(1);
  CLI::App* camera_cmd = app.add_subcommand("camera", "intrinsics and distortion from aprilgrid images");
  std::vector<std::string> images;
  std::string board_path, out_path, model_name = "plumb_bob", report_dir, json_path, camera_name = "camera";
  calib::BoardDetectionOptions detection;
  calib::CameraCalibrationOptions options;
  bool no_completion = false, quiet = false;
  camera_cmd->add_option("images", images, "images of the board (PNG, JPEG; 8/16-bit, gray or colour)")
      ->required();
  camera_cmd->add_option("--board", board_path, "Kalibr aprilgrid target file (aprilgrid.yaml)")->required();
  camera_cmd->add_option("--out", out_path, "camera.yaml to write (ROS camera_info YAML, plumb_bob)")
      ->required();
  camera_cmd->add_option("--model", model_name, "plumb_bob (default), radtan4 (k3 = 0) or none");
  camera_cmd->add_option("--report", report_dir, "folder for views.csv, coverage.png and summary.json");
  camera_cmd->add_option("--json", json_path, "write the summary as JSON");
  camera_cmd->add_option("--name", camera_name, "camera_name in the YAML (default camera)");
  camera_cmd->add_option("--min-corners", options.min_corners_per_view, "a view with fewer is not used (16)");
  camera_cmd->add_option("--max-view-rms", options.max_view_rms_px,
                         "a view worse than this is rejected, px (1.0)");
  camera_cmd->add_option("--threads", detection.threads, "detection threads (default: all cores)");
  camera_cmd->add_flag("--no-grid-completion", no_completion, "only the tags the AprilTag library decodes");
  camera_cmd->add_flag("--quiet", quiet, "no progress or table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("calibrate camera", [&]() {
    try {
      options.model = calib::ParseDistortionModel(model_name);
    } catch (const std::invalid_argument& e) {
      throw InputError({"", 0, "--model"}, e.what());
    }
    options.camera_name = camera_name;
    const calib::AprilGrid grid = calib::ReadAprilGrid(board_path);
    detection.board.completion.enabled = !no_completion;
    detection.progress = !quiet;
    const std::vector<calib::BoardView> views = calib::DetectBoardViews(images, grid, detection);
    const calib::CameraCalibrationSummary summary = calib::CalibrateCamera(views, options);
    if (!quiet) PrintCameraSummary(summary, views);
    const nlohmann::json json = CameraSummaryJson(summary);
    if (!report_dir.empty()) {
      calib::WriteCalibrationReport(report_dir, views, summary);
      WriteStringAtomically(report_dir + "/summary.json", json.dump(1) + "\n");
    }
    if (!json_path.empty()) WriteStringAtomically(json_path, json.dump(1) + "\n");
    if (summary.status != calib::CalibrationStatus::kConverged) {
      throw JobError("no calibration: " + summary.message);
    }
    WriteCameraYaml(out_path, summary.camera);
    return kExitOk;
  });
}

}  // namespace twintag::apps
