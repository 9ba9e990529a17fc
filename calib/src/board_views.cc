#include "twintag/calib/board_views.h"

#include <algorithm>
#include <atomic>
#include <memory>

#include "twintag/common/errors.h"
#include "twintag/common/parallel.h"
#include "twintag/common/progress.h"
#include "twintag/tagdb/gray_image.h"

namespace twintag::calib {

std::string BoardDetectionOptions::Check() const {
  if (threads < 0) return "threads must be >= 0";
  return board.Check();
}

BoardView ToBoardView(const BoardDetection& found, const AprilGrid& grid) {
  BoardView view;
  view.foreign_tags = found.foreign_tags;
  for (const BoardTag& tag : found.tags) {
    const tagdb::TagDetection& detection = tag.detection;
    ++view.tags_found;
    view.from_grid += tag.source == BoardTagSource::kGrid;
    for (int k = 0; k < 4; ++k) {
      if (!tag.corner_valid[k]) continue;
      view.corners.push_back({detection.id, k, detection.corners_px[k], grid.CornerInGrid(detection.id, k)});
    }
  }
  std::sort(view.corners.begin(), view.corners.end(), [](const BoardCorner& a, const BoardCorner& b) {
    return AprilGrid::CornerId(a.tag_id, a.corner) < AprilGrid::CornerId(b.tag_id, b.corner);
  });
  return view;
}

std::vector<BoardView> DetectBoardViews(const std::vector<std::string>& files, const AprilGrid& grid,
                                        const BoardDetectionOptions& options) {
  if (const std::string why = options.Check(); !why.empty()) throw std::invalid_argument(why);
  std::vector<BoardView> views(files.size());
  if (files.empty()) return views;
  std::atomic<long> done{0};
  Progress bar("detecting the grid", static_cast<long>(files.size()), options.progress);
  ParallelFor(files.size(), options.threads, [&]() -> std::function<void(size_t)> {
    auto detector = std::make_shared<const BoardDetector>(grid, options.board);
    return [&, detector](size_t i) {
      const tagdb::GrayImage image = tagdb::LoadGrayImage(files[i]);
      views[i] = ToBoardView(detector->Detect(image), grid);
      views[i].file = files[i];
      views[i].width = image.width;
      views[i].height = image.height;
      ++done;
    };
  });
  bar.Update(done);
  bar.Finish();
  for (const BoardView& view : views) {
    if (view.width != views.front().width || view.height != views.front().height) {
      throw InputError({view.file, 0, ""}, "image is " + std::to_string(view.width) + " x " +
                                               std::to_string(view.height) + ", the first one " +
                                               std::to_string(views.front().width) + " x " +
                                               std::to_string(views.front().height));
    }
  }
  return views;
}

}  // namespace twintag::calib
