#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "twintag/common/angles.h"
#include "twintag/common/dataset.h"
#include "twintag/common/files.h"
#include "twintag/common/trajectory.h"
#include "twintag/tagdb/survey.h"

namespace twintag::apps {

int RunSurvey(int argc, char** argv) {
  CLI::App app{"Survey the AprilTags of a recording into a tag database (Ceres bundle adjustment)",
               "twintag survey"};
  std::string dataset_dir, map_dir, out;
  tagdb::SurveyOptions options;
  bool quiet = false;
  app.add_option("dataset", dataset_dir, "dataset folder (with a camera)")->required();
  app.add_option("--map", map_dir, "map folder of `twintag map` (its trajectory.tum places the camera)")
      ->required();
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
    const std::string trajectory_path = map_dir + "/trajectory.tum";
    if (!IsRegularFile(trajectory_path)) {
      throw InputError({trajectory_path, 0, ""},
                       "no trajectory.tum in the map folder (run `twintag map` first)");
    }
    const std::vector<TimedPose3> trajectory = ReadTum(trajectory_path);
    const Dataset dataset = Dataset::Load(dataset_dir);
    const tagdb::SurveyResult result = tagdb::RunSurvey(dataset, trajectory, options);
    tagdb::WriteTagDatabase(out, result.database);
    const tagdb::SurveySummary& s = result.summary;
    for (const std::string& w : s.warnings) std::fprintf(stderr, "twintag survey: warning: %s\n", w.c_str());
    std::printf("surveyed %s with %s into %s\n", dataset_dir.c_str(), trajectory_path.c_str(), out.c_str());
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
          s.cameras.images, s.cameras.rms_before_px, s.cameras.rms_after_px,
          1e3 * s.cameras.extrinsic_shift_m, s.cameras.extrinsic_rotation_deg,
          1e3 * s.cameras.max_pose_shift_m, s.cameras.max_pose_yaw_deg);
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
    std::printf("wrote:\n  %s\n", out.c_str());
    return kExitOk;
  });
}

}  // namespace twintag::apps
