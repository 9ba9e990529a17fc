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

// One image's detections with what the JSON says of each.
struct ImageTags {
  std::vector<tagdb::TagDetection> found;
  std::vector<const char*> sources;
  std::vector<int> x_junctions;
  std::vector<std::array<bool, 4>> valid;
};

// The board detector when a grid is given, else the tag detector.
class Detectors {
 public:
  Detectors(const std::optional<calib::AprilGrid>& grid, const tagdb::DetectorOptions& options,
            const CameraModel& camera, bool grid_completion) {
    if (grid) {
      calib::BoardDetectorOptions board_options;
      board_options.detector = options;
      board_options.completion.enabled = grid_completion;
      board_ = std::make_unique<calib::BoardDetector>(*grid, board_options, camera);
    } else {
      tags_ = std::make_unique<tagdb::TagDetector>(options, camera);
    }
  }

  ImageTags Detect(const tagdb::GrayImage& image) const {
    ImageTags out;
    if (board_) {
      for (const calib::BoardTag& tag : board_->Detect(image).tags) {
        out.found.push_back(tag.detection);
        out.sources.push_back(calib::BoardTagSourceName(tag.source));
        out.x_junctions.push_back(tag.x_junction_corners);
        out.valid.push_back(tag.corner_valid);
      }
      return out;
    }
    out.found = tags_->Detect(image.data(), image.width, image.height, image.width);
    out.sources.assign(out.found.size(), "library");
    out.x_junctions.assign(out.found.size(), 0);
    out.valid.assign(out.found.size(), {true, true, true, true});
    return out;
  }

 private:
  std::unique_ptr<tagdb::TagDetector> tags_;
  std::unique_ptr<calib::BoardDetector> board_;
};

struct DetectArgs {
  std::vector<std::string> images;
  std::string family = "tag36h11", board_path, camera_path, json_path, draw_dir;
  bool family_given = false;
  tagdb::DetectorOptions options;
  bool library_corners = false, quiet = false, no_completion = false;
};

// The board (if any) and the family it implies; InputError for a family
// that contradicts the board or is unknown.
std::optional<calib::AprilGrid> ResolveFamily(DetectArgs* a) {
  std::optional<calib::AprilGrid> grid;
  if (!a->board_path.empty()) {
    grid = calib::ReadAprilGrid(a->board_path);
    if (a->family_given && a->family != grid->family) {
      throw InputError({a->board_path, 0, ""},
                       "--family " + a->family + " contradicts the board's family " + grid->family);
    }
    a->family = grid->family;
  }
  const std::vector<std::string> known = tagdb::TagFamily::KnownNames();
  if (std::find(known.begin(), known.end(), a->family) == known.end()) {
    std::string list;
    for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
    throw InputError({"", 0, "--family"}, "unknown tag family '" + a->family + "' (known: " + list + ")");
  }
  return grid;
}

int Detect(DetectArgs a) {
  return GuardedRun("detect", [&]() {
    const std::optional<calib::AprilGrid> grid = ResolveFamily(&a);
    a.options.family = a.family;
    a.options.refine_corners = !a.library_corners;
    const CameraModel camera = a.camera_path.empty() ? CameraModel() : ReadCameraYaml(a.camera_path);
    const Detectors detectors(grid, a.options, camera, !a.no_completion);
    if (!a.draw_dir.empty()) std::filesystem::create_directories(a.draw_dir);
    nlohmann::json out;
    out["family"] = a.family;
    out["corner_convention"] = "OpenCV pixel centres; order left-bottom, right-bottom, right-top, left-top";
    nlohmann::json image_list = nlohmann::json::array();
    int total = 0;
    for (const std::string& path : a.images) {
      const tagdb::GrayImage image = tagdb::LoadGrayImage(path);
      if (!a.camera_path.empty() && (image.width != camera.width || image.height != camera.height)) {
        throw InputError({path, 0, ""}, "image is " + std::to_string(image.width) + " x " +
                                            std::to_string(image.height) + ", the camera " +
                                            std::to_string(camera.width) + " x " +
                                            std::to_string(camera.height));
      }
      const ImageTags d = detectors.Detect(image);
      nlohmann::json entry;
      entry["file"] = path;
      entry["width"] = image.width;
      entry["height"] = image.height;
      nlohmann::json tags = nlohmann::json::array();
      int on_board = 0;
      for (size_t i = 0; i < d.found.size(); ++i) {
        tags.push_back(
            DetectionJson(d.found[i], grid ? &*grid : nullptr, d.sources[i], d.x_junctions[i], d.valid[i]));
        if (grid && grid->HasTag(d.found[i].id)) ++on_board;
      }
      entry["tags"] = tags;
      if (grid) entry["board_tags"] = on_board;
      image_list.push_back(entry);
      total += static_cast<int>(d.found.size());
      if (!a.quiet && grid) {
        std::printf("%s: %zu tags, %d of the board's %d\n", path.c_str(), d.found.size(), on_board,
                    grid->num_tags());
      } else if (!a.quiet) {
        std::printf("%s: %zu tags\n", path.c_str(), d.found.size());
      }
      if (!a.draw_dir.empty()) {
        const std::string stem = std::filesystem::path(path).stem().string();
        tagdb::WriteDetectionDrawing(image, d.found, a.draw_dir + "/" + stem + ".png");
      }
    }
    out["images"] = image_list;
    std::printf("detect: %d tags in %zu images\n", total, a.images.size());
    if (!a.json_path.empty()) WriteStringAtomically(a.json_path, out.dump(1) + "\n");
    return kExitOk;
  });
}

}  // namespace

int RunDetect(int argc, char** argv) {
  CLI::App app{"Detect AprilTags (or an aprilgrid) in images, with twintag's sub-pixel corners",
               "twintag detect"};
  DetectArgs a;
  app.add_option("images", a.images, "image files (PNG, JPEG, ...; 8- or 16-bit, gray or colour)")
      ->required();
  app.add_option("--family", a.family, "tag family (default tag36h11; Kalibr grids: tag36h11b2)");
  app.add_option(
      "--board", a.board_path,
      "Kalibr aprilgrid target file: detect its tags (family tag36h11b2) and give grid corner ids");
  app.add_option("--camera", a.camera_path,
                 "camera.yaml: fit tag edges as straight lines in undistorted pixels");
  app.add_option("--json", a.json_path, "write the detections as JSON");
  app.add_option("--draw", a.draw_dir, "write <image stem>.png with the detections drawn into this folder");
  app.add_option("--decimate", a.options.decimate, "AprilTag quad_decimate (default 1)");
  app.add_option("--upsample", a.options.upsample, "2: also search a 2x enlarged image (small tags)");
  app.add_flag("--library-corners", a.library_corners, "the AprilTag library's corners, not refined");
  app.add_flag("--no-grid-completion", a.no_completion,
               "with --board: only the tags the AprilTag library decodes (no prediction from the grid)");
  app.add_flag("--quiet", a.quiet, "no per-image lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  a.family_given = app.count("--family") > 0;
  return Detect(a);
}

}  // namespace twintag::apps
