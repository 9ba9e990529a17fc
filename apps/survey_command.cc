#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_views.h"
#include "twintag/calib/mounting_file.h"
#include "twintag/common/angles.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/dataset.h"
#include "twintag/common/files.h"
#include "twintag/common/image_times.h"
#include "twintag/common/trajectory.h"
#include "twintag/tagdb/survey.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::apps {
namespace {

struct SurveyInputArgs {
  std::string dataset_dir, map_dir, trajectory_file;
  std::vector<std::string> images;
  std::string image_times, camera_file, extrinsics_file, family;
  double tag_size = 0.0;
};

// Exactly one source of base poses: a map folder's trajectory or a file.
std::string TrajectoryPathOf(const SurveyInputArgs& a) {
  if (a.map_dir.empty() == a.trajectory_file.empty())
    throw InputError({"", 0, "--map"}, "give exactly one of --map MAP and --trajectory FILE");
  if (a.trajectory_file.empty()) {
    const std::string path = a.map_dir + "/trajectory.tum";
    if (!IsRegularFile(path))
      throw InputError({path, 0, ""}, "no trajectory.tum in the map folder (run `twintag map` first)");
    return path;
  }
  return a.trajectory_file;
}

// The dataset, or a camera-only recording from --images, with the camera,
// mounting and tags the flags give.
Dataset SurveyedRecording(const SurveyInputArgs& a, const calib::AprilGrid* grid) {
  if (a.dataset_dir.empty() == a.images.empty())
    throw InputError({"", 0, "--images"}, "give a dataset folder or --images, not both or neither");
  if (!a.image_times.empty() && a.images.empty())
    throw InputError({"", 0, "--image-times"}, "--image-times goes with --images (a dataset has images.csv)");
  if (!a.family.empty()) {
    try {
      tagdb::TagFamily::Create(a.family);
    } catch (const std::invalid_argument&) {
      throw InputError({"", 0, "--tag-family"}, "unknown tag family '" + a.family + "'");
    }
  }
  if (a.tag_size != 0.0 && !(a.tag_size > 0.0 && std::isfinite(a.tag_size)))
    throw InputError({"", 0, "--tag-size"}, "must be > 0 m");
  Dataset dataset;
  if (!a.dataset_dir.empty()) {
    dataset = Dataset::Load(a.dataset_dir);
  } else {
    for (const auto& [flag, value] : {std::pair<const char*, bool>{"--camera", !a.camera_file.empty()},
                                      {"--extrinsics", !a.extrinsics_file.empty()},
                                      {"--tag-size", a.tag_size > 0.0 || grid != nullptr}}) {
      if (!value) throw InputError({"", 0, flag}, std::string("a recording of --images needs ") + flag);
    }
    const std::vector<double> times = ImageTimesOf(a.images, a.image_times);
    for (size_t i = 0; i < a.images.size(); ++i) {
      if (!IsRegularFile(a.images[i])) throw InputError({a.images[i], 0, ""}, "no such image");
      dataset.images.push_back({times[i], a.images[i]});
    }
    dataset.info.name = "images";
    dataset.info.camera = CameraMount();
    dataset.info.tags = TagSpec();
  }
  if (!a.camera_file.empty()) {
    dataset.camera = ReadCameraYaml(a.camera_file);
    if (!dataset.info.camera) dataset.info.camera = CameraMount();
    dataset.info.camera->intrinsics_file = a.camera_file;
  }
  if (!a.extrinsics_file.empty()) {
    if (!dataset.info.camera)
      throw InputError({"", 0, "--extrinsics"}, "the dataset has no camera to mount (give --camera too)");
    dataset.info.camera->base_from_camera = calib::ReadBaseFromCamera(a.extrinsics_file);
  }
  if (grid) {
    if (!dataset.info.tags) dataset.info.tags = TagSpec();
    dataset.info.tags->family = grid->family;
    dataset.info.tags->size_m = grid->tag_size_m;
  }
  if (!a.family.empty() || a.tag_size > 0.0) {
    if (!dataset.info.tags) dataset.info.tags = TagSpec();
    if (!a.family.empty()) dataset.info.tags->family = a.family;
    if (a.tag_size > 0.0) dataset.info.tags->size_m = a.tag_size;
  }
  return dataset;
}

// A calibration board's tags by its own detector: every tag of the grid
// with all four corners placed.
std::vector<tagdb::ImageDetections> BoardDetections(const Dataset& dataset, const calib::AprilGrid& grid,
                                                    const tagdb::SurveyOptions& options) {
  std::vector<std::string> files;
  for (const ImageRecord& image : dataset.images) files.push_back(dataset.PathOf(image.file));
  calib::BoardDetectionOptions detection;
  detection.threads = options.threads;
  detection.progress = options.progress;
  const std::vector<calib::BoardView> views = calib::DetectBoardViews(files, grid, detection);
  std::vector<tagdb::ImageDetections> out(views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    out[v].width = views[v].width;
    out[v].height = views[v].height;
    std::map<int, std::vector<const calib::BoardCorner*>> by_tag;
    for (const calib::BoardCorner& c : views[v].corners) by_tag[c.tag_id].push_back(&c);
    for (const auto& [id, corners] : by_tag) {
      if (corners.size() != 4) continue;
      tagdb::TagDetection d;
      d.id = id;
      for (const calib::BoardCorner* c : corners) d.corners_px[c->corner] = c->pixel;
      d.center_px = 0.25 * (d.corners_px[0] + d.corners_px[1] + d.corners_px[2] + d.corners_px[3]);
      out[v].detections.push_back(d);
    }
  }
  return out;
}

// What the survey found, and every tag's figures.
void PrintSurvey(const SurveyInputArgs& in, const std::string& trajectory_path, const std::string& out,
                 const tagdb::SurveyOptions& options, const tagdb::SurveyResult& result) {
  const tagdb::SurveySummary& s = result.summary;
  for (const std::string& w : s.warnings) std::fprintf(stderr, "twintag survey: warning: %s\n", w.c_str());
  std::printf("surveyed %s with %s into %s\n",
              in.dataset_dir.empty() ? (std::to_string(in.images.size()) + " images").c_str()
                                     : in.dataset_dir.c_str(),
              trajectory_path.c_str(), out.c_str());
  std::printf("  %d images (%d unreadable, %d outside the trajectory), %d detections\n", s.images,
              s.images_unreadable, s.images_outside_trajectory, s.detections);
  std::printf(
      "  %d tags (%d left out), %d pairs (%d of %d faces adjusted as planes); detections used %d, rejected "
      "%d; "
      "RMS %.3f px; worst tag %d (%.3f px); bundle adjustment %.2f s, total %.1f s\n",
      s.tags, s.tags_left_out, s.pairs, s.faces_adjusted, s.faces, s.detections_used, s.detections_rejected,
      s.rms_px, s.worst_tag, s.worst_tag_rms_px, s.bundle_seconds, s.seconds);
  if (s.cameras.ran) {
    const Eigen::Vector3d t = s.cameras.base_from_camera.translation();
    const Eigen::Quaterniond q(s.cameras.base_from_camera.linear());
    std::printf(
        "  cameras refined over %d images: RMS %.3f -> %.3f px; mounting moved %.1f mm, %.2f deg; "
        "robot poses moved up to %.1f mm, %.2f deg\n",
        s.cameras.images, s.cameras.rms_before_px, s.cameras.rms_after_px, 1e3 * s.cameras.extrinsic_shift_m,
        s.cameras.extrinsic_rotation_deg, 1e3 * s.cameras.max_pose_shift_m, s.cameras.max_pose_yaw_deg);
    if (options.cameras.refine_extrinsics) {
      std::printf(
          "  refined base_from_camera: translation [%.4f, %.4f, %.4f], quaternion xyzw [%.5f, %.5f, %.5f, "
          "%.5f]\n",
          t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    }
  }
  std::printf("  %4s %6s %8s %9s %9s %9s\n", "id", "views", "rms_px", "sigma_xy", "sigma_z", "sigma_rot");
  for (const tagdb::TagRecord& t : result.database.tags) {
    const double sxy = t.covariance ? std::sqrt((*t.covariance)(0, 0) + (*t.covariance)(1, 1)) : -1.0;
    const double sz = t.covariance ? std::sqrt((*t.covariance)(2, 2)) : -1.0;
    const double sr = t.covariance
                          ? std::sqrt((*t.covariance)(3, 3) + (*t.covariance)(4, 4) + (*t.covariance)(5, 5))
                          : -1.0;
    std::printf("  %4d %6d %8.3f %8.1fmm %8.1fmm %7.3fdeg\n", t.id, t.observations.value_or(0),
                t.reprojection_rms_px.value_or(0.0), sxy * 1e3, sz * 1e3, DegFromRad(sr));
  }
}

}  // namespace

int RunSurvey(int argc, char** argv) {
  CLI::App app{"Survey the AprilTags of a recording into a tag database (Ceres bundle adjustment)",
               "twintag survey"};
  SurveyInputArgs in;
  std::string out, board;
  tagdb::SurveyOptions options;
  bool quiet = false;
  app.add_option("dataset", in.dataset_dir, "dataset folder (with a camera); or give --images");
  app.add_option("--map", in.map_dir, "map folder of `twintag map` (its trajectory.tum places the camera)");
  app.add_option("--trajectory", in.trajectory_file,
                 "the base's poses instead of a map's (TUM, or EuRoC/ASL CSV as motion capture writes)");
  app.add_option("--images", in.images,
                 "a camera-only recording: these images (times from their names in ns, or --image-times)");
  app.add_option("--image-times", in.image_times,
                 "with --images: the images' times (a dataset's images.csv or a EuRoC data.csv)");
  app.add_option("--camera", in.camera_file, "intrinsics (camera.yaml); replaces the dataset's");
  app.add_option(
      "--extrinsics", in.extrinsics_file,
      "the mounting from `twintag calibrate extrinsics` (base_from_camera); replaces the dataset's");
  app.add_option("--tag-family", in.family,
                 "tag family (e.g. tag36h11b2 for a Kalibr aprilgrid); replaces the dataset's");
  app.add_option("--tag-size", in.tag_size, "tag size, m (the black square's edge); replaces the dataset's");
  app.add_option("--board", board,
                 "a Kalibr aprilgrid file: its tags found by the board detector (grid completion, corners on "
                 "their X-junctions); family and size from it unless given");
  app.add_option("--out", out, "tag database to write (YAML)")->required();
  app.add_option("--min-detections", options.min_detections,
                 "a tag seen fewer times is left out (default 2)");
  app.add_option("--pairs", options.pairs_file, "pairs file (twintag-pairs) replacing the discovered pairs");
  app.add_option("--pair-distance", options.pairs.max_distance_m, "largest pair baseline, m (default 1.0)");
  app.add_option("--threads", options.threads, "detection threads (default: all cores)");
  app.add_option("--decimate", options.detector.decimate, "AprilTag quad_decimate (default 1)");
  app.add_option(
      "--upsample", options.detector.upsample,
      "2: also search a 2x enlarged image, for tags under ~15 px across (4x the search time; default 1)");
  bool library_corners = false, no_face_prior = false;
  app.add_flag("--no-face-prior", no_face_prior,
               "solve every tag alone (no coplanar-face prior for the tags of a pair)");
  app.add_flag("--library-corners", library_corners,
               "use the AprilTag library's corners as detected (no sub-pixel refinement of our own)");
  app.add_flag("--refine-poses", options.cameras.refine_poses,
               "refine each image's robot pose too, held by the trajectory (prior 2 cm, 0.3 deg)");
  app.add_flag("--refine-extrinsics", options.cameras.refine_extrinsics,
               "refine the camera mounting (base_from_camera) too; the refined mounting is printed");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("survey", [&]() {
    options.progress = !quiet;
    options.detector.refine_corners = !library_corners;
    options.face_prior = !no_face_prior;
    const std::string trajectory_path = TrajectoryPathOf(in);
    const std::vector<TimedPose3> trajectory =
        in.map_dir.empty() ? ReadPoseTrack(trajectory_path) : ReadTum(trajectory_path);
    std::optional<calib::AprilGrid> grid;
    if (!board.empty()) grid = calib::ReadAprilGrid(board);
    const Dataset dataset = SurveyedRecording(in, grid ? &*grid : nullptr);
    tagdb::SurveyResult result;
    if (grid) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<tagdb::ImageDetections> found = BoardDetections(dataset, *grid, options);
      result = tagdb::RunSurvey(dataset, trajectory, options, found);
      // The survey's own seconds leave out the board's detection.
      result.summary.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } else {
      result = tagdb::RunSurvey(dataset, trajectory, options);
    }
    tagdb::WriteTagDatabase(out, result.database);
    PrintSurvey(in, trajectory_path, out, options, result);
    std::printf("wrote:\n  %s\n", out.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
