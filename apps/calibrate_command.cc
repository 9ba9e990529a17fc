#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "commands.h"
#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_views.h"
#include "twintag/calib/calibration_report.h"
#include "twintag/calib/camera_calibration.h"
#include "twintag/calib/hand_eye.h"
#include "twintag/calib/mounting_file.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/image_times.h"
#include "twintag/common/trajectory.h"

namespace twintag::apps {

namespace {

// Tags the calibrated camera says were in view and were not found.
std::string MissedTags(const calib::CameraCalibrationSummary& s, const std::vector<calib::BoardView>& views,
                       const calib::AprilGrid& grid, size_t v, int* in_view) {
  const calib::ViewCoverage coverage = calib::CalibratedViewCoverage(s, views, grid, v);
  *in_view = coverage.tags_in_view;
  return calib::TagIdList(coverage.missed_tags);
}

void PrintCameraSummary(const calib::CameraCalibrationSummary& s, const std::vector<calib::BoardView>& views,
                        const calib::AprilGrid& grid) {
  std::printf("%-28s %5s %7s %7s %5s %8s %8s  %s\n", "view", "tags", "in view", "corners", "used", "rms px",
              "max px", "");
  for (size_t v = 0; v < s.views.size(); ++v) {
    const calib::ViewResidual& r = s.views[v];
    const std::string name = std::filesystem::path(r.file).filename().string();
    int in_view = 0;
    const std::string missed = MissedTags(s, views, grid, v, &in_view);
    const std::string note = r.rejected ? "rejected: " + r.why : missed.empty() ? "" : "missed " + missed;
    std::printf("%-28s %5d %7d %7d %5d %8.3f %8.3f  %s\n", name.c_str(), views[v].tags_found, in_view,
                r.corners, r.used, r.rms_px, r.max_px, note.c_str());
  }
  const CameraModel& c = s.camera;
  std::printf("\ncalibrate camera: %s, %d views, %d corners (%d outliers left out), rms %.4f px\n",
              calib::CalibrationStatusName(s.status), s.views_used, s.corners_used, s.outlier_corners,
              s.rms_px);
  std::printf("  fx %.3f +- %.3f  fy %.3f +- %.3f  cx %.3f +- %.3f  cy %.3f +- %.3f\n", c.fx, s.stddev[0],
              c.fy, s.stddev[1], c.cx, s.stddev[2], c.cy, s.stddev[3]);
  std::printf("  k1 %.5f  k2 %.5f  p1 %.6f  p2 %.6f  k3 %.5f\n", c.distortion[0], c.distortion[1],
              c.distortion[2], c.distortion[3], c.distortion[4]);
  std::printf("  the corners reach %.0f%% of the image's cells\n", 100.0 * s.coverage);
}

nlohmann::json CameraSummaryJson(const calib::CameraCalibrationSummary& s,
                                 const std::vector<calib::BoardView>& views, const calib::AprilGrid& grid) {
  const CameraModel& c = s.camera;
  nlohmann::json j;
  j["status"] = calib::CalibrationStatusName(s.status);
  j["message"] = s.message;
  j["rms_px"] = s.rms_px;
  j["views_used"] = s.views_used;
  j["corners_used"] = s.corners_used;
  j["outlier_corners"] = s.outlier_corners;
  j["coverage"] = s.coverage;
  j["width"] = c.width;
  j["height"] = c.height;
  j["fx"] = c.fx;
  j["fy"] = c.fy;
  j["cx"] = c.cx;
  j["cy"] = c.cy;
  j["distortion"] = c.distortion;
  j["stddev"] = {{"fx", s.stddev[0]}, {"fy", s.stddev[1]}, {"cx", s.stddev[2]}, {"cy", s.stddev[3]}};
  nlohmann::json view_list = nlohmann::json::array();
  for (size_t v = 0; v < s.views.size(); ++v) {
    const calib::ViewResidual& r = s.views[v];
    int in_view = 0;
    const std::string missed = MissedTags(s, views, grid, v, &in_view);
    const Eigen::Quaterniond q(r.camera_from_grid.linear());
    const Eigen::Vector3d t = r.camera_from_grid.translation();
    view_list.push_back({{"file", r.file},
                         {"corners", r.corners},
                         {"used", r.used},
                         {"rms_px", r.rms_px},
                         {"max_px", r.max_px},
                         {"rejected", r.rejected},
                         {"why", r.why},
                         {"tags", views[v].tags_found},
                         {"tags_in_view", in_view},
                         {"missed_tags", missed},
                         {"camera_from_grid", {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}}});
  }
  j["views"] = view_list;
  return j;
}

// "; file: why" for each view `unused` says was not used (the first ones,
// up to a few lines): what a user needs to fix the input.
template <typename View, typename Unused>
std::string WhyNotUsed(const std::vector<View>& views, Unused unused) {
  std::string out;
  for (const View& v : views) {
    if (unused(v) && out.size() < 400)
      out += "; " + std::filesystem::path(v.file).filename().string() + ": " + v.why;
  }
  return out;
}

struct CameraArgs {
  std::vector<std::string> images;
  std::string board_path, out_path, model_name = "plumb_bob", report_dir, json_path, camera_name = "camera";
  calib::BoardDetectionOptions detection;
  calib::CameraCalibrationOptions options;
  bool no_completion = false;
  int stability_subsets = 0;
  bool quiet = false;
};

struct ExtrinsicsArgs {
  std::vector<std::string> images;
  std::string board, camera, trajectory, target_trajectory, out, refined_camera_out, image_times;
  calib::HandEyeOptions hand_eye;
  bool quiet = false;
};

void PrintExtrinsics(const calib::HandEyeSummary& s, bool refined_intrinsics, bool quiet) {
  if (!quiet) {
    std::printf("%-28s %7s %8s %8s  %s\n", "view", "corners", "pnp px", "rig px", "");
    for (const calib::HandEyeView& v : s.views) {
      std::printf("%-28s %7d %8.3f %8.3f  %s\n", std::filesystem::path(v.file).filename().string().c_str(),
                  v.corners, v.pnp_rms_px, v.rms_px, v.used ? "" : ("not used: " + v.why).c_str());
    }
  }
  std::printf("calibrate extrinsics: %s, %d views, %d corners, rms %.4f px\n",
              calib::HandEyeStatusName(s.status), s.views_used, s.corners_used, s.rms_px);
  if (s.status != calib::HandEyeStatus::kSolved) return;
  const Eigen::Vector3d t = s.base_from_camera.translation();
  std::printf(
      "  base_from_camera t [%.4f, %.4f, %.4f] m +- [%.4f, %.4f, %.4f]; rotation +- [%.3f, %.3f, %.3f] "
      "deg\n",
      t.x(), t.y(), t.z(), s.translation_sigma_m.x(), s.translation_sigma_m.y(), s.translation_sigma_m.z(),
      s.rotation_sigma_deg.x(), s.rotation_sigma_deg.y(), s.rotation_sigma_deg.z());
  std::printf(
      "  %d view pairs: relative rotation board vs rig median %.3f deg (90%%: %.3f), translation median "
      "%.1f mm\n",
      s.pairs, s.median_rotation_error_deg, s.p90_rotation_error_deg, 1e3 * s.median_translation_error_m);
  std::printf("  rotation angles alone (independent of the mounting): median difference %.3f deg\n",
              s.median_angle_error_deg);
  if (refined_intrinsics) {
    std::printf(
        "  refined camera: fx %.3f fy %.3f cx %.3f cy %.3f  k1 %.5f k2 %.5f p1 %.6f p2 %.6f k3 %.5f\n",
        s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy, s.camera.distortion[0], s.camera.distortion[1],
        s.camera.distortion[2], s.camera.distortion[3], s.camera.distortion[4]);
  }
}

int CalibrateExtrinsics(const ExtrinsicsArgs& a) {
  return GuardedRun("calibrate extrinsics", [&]() {
    const calib::AprilGrid grid = calib::ReadAprilGrid(a.board);
    const CameraModel camera = ReadCameraYaml(a.camera);
    const std::vector<double> times = ImageTimesOf(a.images, a.image_times);
    const std::vector<TimedPose3> base_track = ReadPoseTrack(a.trajectory);
    const std::vector<TimedPose3> target_track =
        a.target_trajectory.empty() ? std::vector<TimedPose3>() : ReadPoseTrack(a.target_trajectory);
    calib::BoardDetectionOptions detection;
    detection.progress = !a.quiet;
    const std::vector<calib::BoardView> views = calib::DetectBoardViews(a.images, grid, detection);
    for (const calib::BoardView& v : views) {
      if (v.width != camera.width || v.height != camera.height) {
        throw InputError({v.file, 0, ""}, "image is " + std::to_string(v.width) + " x " +
                                              std::to_string(v.height) + ", the camera " +
                                              std::to_string(camera.width) + " x " +
                                              std::to_string(camera.height));
      }
    }
    const calib::HandEyeSummary s =
        calib::CalibrateHandEye(views, times, camera, base_track, target_track, a.hand_eye);
    PrintExtrinsics(s, a.hand_eye.refine_intrinsics, a.quiet);
    if (s.status == calib::HandEyeStatus::kTooFewViews) {
      // The images and the trajectory cannot place a camera (a trajectory
      // that does not cover them, views without a board): bad input, named.
      throw InputError({a.trajectory, 0, ""}, "no extrinsics: " + s.message +
                                                  WhyNotUsed(s.views, [](const auto& v) { return !v.used; }));
    }
    if (s.status != calib::HandEyeStatus::kSolved) throw JobError("no extrinsics: " + s.message);
    calib::WriteMountingFile(a.out, s);
    if (!a.refined_camera_out.empty()) WriteCameraYaml(a.refined_camera_out, s.camera);
    return kExitOk;
  });
}

// Leave-5-out recalibrations: how far fx, fy, cx, cy move; printed and added
// to the JSON.
void ReportStability(const std::vector<calib::BoardView>& views,
                     const calib::CameraCalibrationSummary& summary, const CameraArgs& a,
                     nlohmann::json* out_json) {
  std::mt19937 rng(1);
  constexpr int kLeaveOut = 5;
  const calib::StabilitySummary st =
      calib::LeaveOutStability(views, summary, a.options, kLeaveOut, a.stability_subsets, &rng);
  std::printf(
      "  leaving out %d views (%d calibrations): max change fx %.3f fy %.3f cx %.3f cy %.3f px "
      "(rms %.3f %.3f %.3f %.3f)\n",
      kLeaveOut, st.subsets, st.max_change_px[0], st.max_change_px[1], st.max_change_px[2],
      st.max_change_px[3], st.rms_change_px[0], st.rms_change_px[1], st.rms_change_px[2],
      st.rms_change_px[3]);
  (*out_json)["stability"] = {{"leave_out", kLeaveOut},
                              {"calibrations", st.subsets},
                              {"max_change_px", st.max_change_px},
                              {"rms_change_px", st.rms_change_px}};
}

int CalibrateCameraCommand(CameraArgs a) {
  return GuardedRun("calibrate camera", [&]() {
    try {
      a.options.model = calib::ParseDistortionModel(a.model_name);
    } catch (const std::invalid_argument& e) {
      throw InputError({"", 0, "--model"}, e.what());
    }
    a.options.camera_name = a.camera_name;
    if (const std::string why = a.options.Check(); !why.empty()) throw InputError({"", 0, "options"}, why);
    const calib::AprilGrid grid = calib::ReadAprilGrid(a.board_path);
    a.detection.board.completion.enabled = !a.no_completion;
    a.detection.progress = !a.quiet;
    const std::vector<calib::BoardView> views = calib::DetectBoardViews(a.images, grid, a.detection);
    const calib::CameraCalibrationSummary summary = calib::CalibrateCamera(views, a.options);
    if (!a.quiet) PrintCameraSummary(summary, views, grid);
    nlohmann::json out_json = CameraSummaryJson(summary, views, grid);
    if (a.stability_subsets > 0 && summary.status == calib::CalibrationStatus::kConverged)
      ReportStability(views, summary, a, &out_json);
    if (!a.report_dir.empty()) {
      calib::WriteCalibrationReport(a.report_dir, views, grid, summary);
      WriteStringAtomically(a.report_dir + "/summary.json", out_json.dump(1) + "\n");
    }
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, out_json.dump(1) + "\n");
    if (summary.status == calib::CalibrationStatus::kTooFewViews ||
        summary.status == calib::CalibrationStatus::kPoorCoverage) {
      // The images cannot calibrate a camera: bad input, named.
      throw InputError({"", 0, "images"},
                       "no calibration: " + summary.message +
                           WhyNotUsed(summary.views, [](const auto& v) { return v.rejected; }));
    }
    if (summary.status != calib::CalibrationStatus::kConverged)
      throw JobError("no calibration: " + summary.message);
    WriteCameraYaml(a.out_path, summary.camera);
    return kExitOk;
  });
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  CLI::App app{"Calibrate a camera from aprilgrid views, or its mounting on a tracked rig",
               "twintag calibrate"};
  app.require_subcommand(1);
  CLI::App* camera_cmd = app.add_subcommand("camera", "intrinsics and distortion from aprilgrid images");
  CameraArgs c;
  camera_cmd->add_option("images", c.images, "images of the board (PNG, JPEG; 8/16-bit, gray or colour)")
      ->required();
  camera_cmd->add_option("--board", c.board_path, "Kalibr aprilgrid target file (aprilgrid.yaml)")
      ->required();
  camera_cmd->add_option("--out", c.out_path, "camera.yaml to write (ROS camera_info YAML, plumb_bob)")
      ->required();
  camera_cmd->add_option("--model", c.model_name, "plumb_bob (default), radtan4 (k3 = 0) or none");
  camera_cmd->add_option("--report", c.report_dir, "folder for views.csv, coverage.png and summary.json");
  camera_cmd->add_option("--json", c.json_path, "write the summary as JSON");
  camera_cmd->add_option("--name", c.camera_name, "camera_name in the YAML (default camera)");
  camera_cmd->add_option("--min-corners", c.options.min_corners_per_view,
                         "a view with fewer is not used (16)");
  camera_cmd->add_option("--max-view-rms", c.options.max_view_rms_px,
                         "a view worse than this is rejected, px (1.0)");
  camera_cmd->add_option("--min-coverage", c.options.min_coverage,
                         "the share of the image's 4 x 4 cells the corners must reach (0.5)");
  camera_cmd->add_option("--threads", c.detection.threads, "detection threads (default: all cores)");
  camera_cmd->add_flag("--no-grid-completion", c.no_completion, "only the tags the AprilTag library decodes");
  camera_cmd->add_option("--stability", c.stability_subsets,
                         "also recalibrate without 5 views, N random subsets + consecutive blocks (seed 1), "
                         "and print how far fx, fy, cx, cy move");
  camera_cmd->add_flag("--quiet", c.quiet, "no progress or table");
  CLI::App* extrinsics_cmd = app.add_subcommand(
      "extrinsics",
      "the camera's mounting on a tracked rig (hand-eye) from aprilgrid images and the rig's poses");
  ExtrinsicsArgs e;
  extrinsics_cmd
      ->add_option(
          "images", e.images,
          "images named <timestamp_ns>.<ext> (EuRoC / Kalibr layout), or any names with --image-times")
      ->required();
  extrinsics_cmd->add_option(
      "--image-times", e.image_times,
      "the images' times from an index: a twintag dataset's images.csv (t,file; s) or a EuRoC data.csv "
      "(#timestamp [ns],filename); matched by name without folder and extension");
  extrinsics_cmd->add_option("--board", e.board, "Kalibr aprilgrid target file")->required();
  extrinsics_cmd->add_option("--camera", e.camera, "camera.yaml (e.g. from calibrate camera)")->required();
  extrinsics_cmd
      ->add_option(
          "--trajectory", e.trajectory,
          "the rig's poses world_from_base: TUM, or a EuRoC/ASL CSV (timestamp [ns],x,y,z,qx,qy,qz,qw)")
      ->required();
  extrinsics_cmd->add_option("--target-trajectory", e.target_trajectory,
                             "the board's poses world_from_target, if it was tracked too (same formats)");
  extrinsics_cmd->add_option("--out", e.out, "extrinsics YAML to write (base_from_camera with its sigmas)")
      ->required();
  extrinsics_cmd->add_option("--max-pose-gap", e.hand_eye.max_pose_gap_s,
                             "interpolate rig poses only across gaps up to this, s (0.1)");
  extrinsics_cmd->add_flag("--refine-intrinsics", e.hand_eye.refine_intrinsics,
                           "refine the intrinsics and distortion with the rig's poses too");
  extrinsics_cmd->add_option("--camera-out", e.refined_camera_out,
                             "with --refine-intrinsics: write the refined camera.yaml");
  extrinsics_cmd->add_flag("--quiet", e.quiet, "no progress or table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitOk : kExitBadInput;
  }
  if (extrinsics_cmd->parsed()) return CalibrateExtrinsics(e);
  return CalibrateCameraCommand(c);
}

}  // namespace twintag::apps
