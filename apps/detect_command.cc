#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "twintag/calib/aprilgrid.h"
#include "twintag/calib/board_detector.h"
#include "twintag/common/atomic_output.h"
#include "twintag/common/camera_model.h"
#include "twintag/common/files.h"
#include "twintag/tagdb/detection_drawing.h"
#include "twintag/tagdb/detector.h"
#include "twintag/tagdb/gray_image.h"
#include "twintag/tagdb/tag_family.h"

namespace twintag::apps {

namespace {

nlohmann::json DetectionJson(const tagdb::TagDetection& d, const calib::AprilGrid* grid, const char* source,
                             int x_junction_corners, const std::array<bool, 4>& corner_valid) {
  nlohmann::json tag;
  tag["id"] = d.id;
  nlohmann::json corners = nlohmann::json::array();
  for (const Eigen::Vector2d& c : d.corners_px) corners.push_back({c.x(), c.y()});
  tag["corners"] = corners;
  tag["center"] = {d.center_px.x(), d.center_px.y()};
  tag["hamming"] = d.hamming;
  tag["decision_margin"] = d.decision_margin;
  tag["corner_method"] = tagdb::CornerMethodName(d.corner_method);
  tag["source"] = source;
  if (grid != nullptr && grid->HasTag(d.id)) {
    tag["x_junction_corners"] = x_junction_corners;
    tag["corner_valid"] = corner_valid;
    tag["grid_corner_ids"] = {calib::AprilGrid::CornerId(d.id, 0), calib::AprilGrid::CornerId(d.id, 1),
                              calib::AprilGrid::CornerId(d.id, 2), calib::AprilGrid::CornerId(d.id, 3)};
  }
  return tag;
}

}  // namespace

int RunDetect(int argc, char** argv) {
  CLI::App app{"Detect AprilTags (or an aprilgrid) in images, with twintag's sub-pixel corners",
               "twintag detect"};
  std::vector<std::string> images;
  std::string family = "tag36h11", board_path, camera_path, json_path, draw_dir;
  tagdb::DetectorOptions options;
  bool library_corners = false, quiet = false, no_completion = false;
  app.add_option("images", images, "image files (PNG, JPEG, ...; 8- or 16-bit, gray or colour)")->required();
  app.add_option("--family", family, "tag family (default tag36h11; Kalibr grids: tag36h11b2)");
  app.add_option(
      "--board", board_path,
      "Kalibr aprilgrid target file: detect its tags (family tag36h11b2) and give grid corner ids");
  app.add_option("--camera", camera_path,
                 "camera.yaml: fit tag edges as straight lines in undistorted pixels");
  app.add_option("--json", json_path, "write the detections as JSON");
  app.add_option("--draw", draw_dir, "write <image stem>.png with the detections drawn into this folder");
  app.add_option("--decimate", options.decimate, "AprilTag quad_decimate (default 1)");
  app.add_option("--upsample", options.upsample, "2: also search a 2x enlarged image (small tags)");
  app.add_flag("--library-corners", library_corners, "the AprilTag library's corners, not refined");
  app.add_flag("--no-grid-completion", no_completion,
               "with --board: only the tags the AprilTag library decodes (no prediction from the grid)");
  app.add_flag("--quiet", quiet, "no per-image lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return GuardedRun("detect", [&]() {
    std::optional<calib::AprilGrid> grid;
    if (!board_path.empty()) {
      grid = calib::ReadAprilGrid(board_path);
      if (app.count("--family") > 0 && family != grid->family) {
        throw InputError({board_path, 0, ""},
                         "--family " + family + " contradicts the board's family " + grid->family);
      }
      family = grid->family;
    }
    const std::vector<std::string> known = tagdb::TagFamily::KnownNames();
    if (std::find(known.begin(), known.end(), family) == known.end()) {
      std::string list;
      for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
      throw InputError({"", 0, "--family"}, "unknown tag family '" + family + "' (known: " + list + ")");
    }
    options.family = family;
    options.refine_corners = !library_corners;
    const CameraModel camera = camera_path.empty() ? CameraModel() : ReadCameraYaml(camera_path);
    std::unique_ptr<tagdb::TagDetector> tag_detector;
    std::unique_ptr<calib::BoardDetector> board_detector;
    if (grid) {
      calib::BoardDetectorOptions board_options;
      board_options.detector = options;
      board_options.completion.enabled = !no_completion;
      board_detector = std::make_unique<calib::BoardDetector>(*grid, board_options, camera);
    } else {
      tag_detector = std::make_unique<tagdb::TagDetector>(options, camera);
    }
    if (!draw_dir.empty()) std::filesystem::create_directories(draw_dir);
    nlohmann::json out;
    out["family"] = family;
    out["corner_convention"] = "OpenCV pixel centres; order left-bottom, right-bottom, right-top, left-top";
    nlohmann::json image_list = nlohmann::json::array();
    int total = 0;
    for (const std::string& path : images) {
      const tagdb::GrayImage image = tagdb::LoadGrayImage(path);
      if (!camera_path.empty() && (image.width != camera.width || image.height != camera.height)) {
        throw InputError({path, 0, ""}, "image is " + std::to_string(image.width) + " x " +
                                            std::to_string(image.height) + ", the camera " +
                                            std::to_string(camera.width) + " x " +
                                            std::to_string(camera.height));
      }
      std::vector<tagdb::TagDetection> found;
      std::vector<const char*> sources;
      std::vector<int> x_junctions;
      std::vector<std::array<bool, 4>> valid;
      if (board_detector) {
        for (const calib::BoardTag& tag : board_detector->Detect(image).tags) {
          found.push_back(tag.detection);
          sources.push_back(calib::BoardTagSourceName(tag.source));
          x_junctions.push_back(tag.x_junction_corners);
          valid.push_back(tag.corner_valid);
        }
      } else {
        found = tag_detector->Detect(image.data(), image.width, image.height, image.width);
        sources.assign(found.size(), "library");
        x_junctions.assign(found.size(), 0);
        valid.assign(found.size(), {true, true, true, true});
      }
      nlohmann::json entry;
      entry["file"] = path;
      entry["width"] = image.width;
      entry["height"] = image.height;
      nlohmann::json tags = nlohmann::json::array();
      int on_board = 0;
      for (size_t i = 0; i < found.size(); ++i) {
        tags.push_back(
            DetectionJson(found[i], grid ? &*grid : nullptr, sources[i], x_junctions[i], valid[i]));
        if (grid && grid->HasTag(found[i].id)) ++on_board;
      }
      entry["tags"] = tags;
      if (grid) entry["board_tags"] = on_board;
      image_list.push_back(entry);
      total += static_cast<int>(found.size());
      if (!quiet) {
        if (grid) {
          std::printf("%s: %zu tags, %d of the board's %d\n", path.c_str(), found.size(), on_board,
                      grid->num_tags());
        } else {
          std::printf("%s: %zu tags\n", path.c_str(), found.size());
        }
      }
      if (!draw_dir.empty()) {
        const std::string stem = std::filesystem::path(path).stem().string();
        tagdb::WriteDetectionDrawing(image, found, draw_dir + "/" + stem + ".png");
      }
    }
    out["images"] = image_list;
    std::printf("detect: %d tags in %zu images\n", total, images.size());
    if (!json_path.empty()) WriteStringAtomically(json_path, out.dump(1) + "\n");
    return kExitOk;
  });
}

}  // namespace twintag::apps
